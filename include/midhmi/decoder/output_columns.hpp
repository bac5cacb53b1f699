#pragma once
// The Decoder's outputs as table rows: the columns of `midhmi decode`'s CSV
// (docs/decoder.md), also what the Python package returns as arrays, so
// that every table of outputs has the same columns in the same order.
//
//   t, window, valid, flags, predicted, gesture, p_<class>..., force_estimate,
//   grip_force, pose_valid, hand_px..hand_pz, hand_qw..hand_qz,
//   delta_px..delta_pz, robot_px..robot_pz, robot_qw..robot_qz
#include <span>
#include <string>
#include <vector>

#include "midhmi/decoder.hpp"

namespace midhmi::decoder {

/// The column names for a model's classes.
std::vector<std::string> output_columns(std::span<const std::string> classes);

/// Writes `o` into `row` (output_columns(...).size() values).
void output_row(const DecoderOutput& o, std::span<double> row) noexcept;

}  // namespace midhmi::decoder
