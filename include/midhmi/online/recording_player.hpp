#pragma once
// Plays a recording into a Decoder the way live devices would deliver it,
// through the same session merge as `midhmi serve`: every stream's samples
// in time order, one push at a time, the Decoder polled after each push.
// `midhmi decode`, the demo and the tests use it, so that offline decoding
// is the live computation.
#include <functional>
#include <string>

#include "midhmi/decoder.hpp"
#include "midhmi/io/recording.hpp"

namespace midhmi::online {

/// Pushes every sample of `r` (sEMG, hand IMU, forearm IMU) into `d` in
/// time order, calling `on_output` for every output; at the end the
/// decoder is flushed and the last outputs delivered. Returns the count.
/// InputError when the recording does not fit the model (channels, rate,
/// missing streams the model needs).
long play_recording(Decoder& d, const io::Recording& r, const std::function<void(const DecoderOutput&)>& on_output,
                    const std::string& source = "recording");

}  // namespace midhmi::online
