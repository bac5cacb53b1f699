#include "midhmi/decoder/output_columns.hpp"

namespace midhmi::decoder {

std::vector<std::string> output_columns(std::span<const std::string> classes) {
  std::vector<std::string> h = {"t", "window", "valid", "flags", "predicted", "gesture"};
  for (const auto& c : classes) h.push_back("p_" + c);
  for (const char* c : {"force_estimate", "grip_force", "pose_valid", "hand_px", "hand_py", "hand_pz", "hand_qw", "hand_qx", "hand_qy",
                        "hand_qz", "delta_px", "delta_py", "delta_pz", "robot_px", "robot_py", "robot_pz", "robot_qw", "robot_qx",
                        "robot_qy", "robot_qz"})
    h.push_back(c);
  return h;
}

void output_row(const DecoderOutput& o, std::span<double> row) noexcept {
  std::size_t i = 0;
  row[i++] = o.t;
  row[i++] = double(o.window);
  row[i++] = o.valid;
  row[i++] = o.flags;
  row[i++] = o.predicted;
  row[i++] = o.gesture;
  for (Eigen::Index c = 0; c < o.probabilities.size(); ++c) row[i++] = o.probabilities[c];
  for (double v : {o.force_estimate, o.grip_force, double(o.pose_valid), o.hand_position.x(), o.hand_position.y(), o.hand_position.z(),
                   o.hand_orientation.w(), o.hand_orientation.x(), o.hand_orientation.y(), o.hand_orientation.z(), o.delta_p.x(),
                   o.delta_p.y(), o.delta_p.z(), o.robot_position.x(), o.robot_position.y(), o.robot_position.z(),
                   o.robot_orientation.w(), o.robot_orientation.x(), o.robot_orientation.y(), o.robot_orientation.z()})
    row[i++] = v;
}

}  // namespace midhmi::decoder
