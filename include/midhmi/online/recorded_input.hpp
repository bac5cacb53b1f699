#pragma once
// The streams of a recording as merge inputs: its samples, in their own
// time, without copying them (the recording must outlive the inputs).
#include <memory>
#include <string>
#include <vector>

#include "midhmi/io/recording.hpp"
#include "midhmi/online/input.hpp"

namespace midhmi::online {

/// The sEMG, the hand IMU (acc and gyro, with its quaternion where the
/// recording has one) and the forearm IMU's orientation, as far as the
/// recording has them. InputError naming `source` when the recording does
/// not fit the decoder (no sEMG, another channel count or rate, a hand IMU
/// without acc or gyro).
std::vector<std::unique_ptr<Input>> recorded_inputs(const io::Recording& r, const Decoder& decoder, const std::string& source);

}  // namespace midhmi::online
