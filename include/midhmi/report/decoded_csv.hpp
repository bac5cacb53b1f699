#pragma once
// The per-window table `midhmi decode --out` writes, read back for the
// report: the class names (from the p_<class> columns) and the columns the
// page plots, each checked.
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "midhmi/eval/decode_metrics.hpp"
#include "midhmi/io/csv.hpp"

namespace midhmi::report {

struct DecodedSession {
  std::string source;               ///< the file, for messages
  std::vector<std::string> classes; ///< from p_<class>, in column order
  std::vector<double> t;            ///< s, each window's last sEMG sample
  std::vector<long> window;
  std::vector<char> valid, pose_valid;
  std::vector<int> predicted, gesture;
  std::vector<double> force_estimate, grip_force;  ///< N
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> hand_position;  ///< m
  Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> hand_orientation;  ///< w, x, y, z
  /// The position command p_Rc (m), from the robot_p* columns (zero where a table has none).
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> robot_position;
  std::size_t size() const noexcept { return t.size(); }
  /// What eval::decode_metrics() scores.
  std::vector<eval::DecodedWindow> windows() const;
};

/// The columns a decoded table must have (besides at least one p_<class>).
const std::vector<std::string>& decoded_columns();

/// Reads `midhmi decode` output. InputError naming the file and what is
/// wrong: a missing column ("decoded.csv: no column 'grip_force' ..."), no
/// p_<class> column, a class index outside the classes (with its line),
/// times that do not increase, no rows.
DecodedSession read_decoded(const std::filesystem::path& path);
DecodedSession decoded_from_table(const io::CsvTable& table);

}  // namespace midhmi::report
