#pragma once
// The IMU CSV format of `midhmi pose` (docs/pose.md): columns by header
// name, t, ax, ay, az, gx, gy, gz, optionally qw, qx, qy, qz (the IMU's
// on-board orientation), a 0/1 stationarity column, and px, py, pz
// (reference positions, used by evaluations).
#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "midhmi/geometry/quaternion.hpp"
#include "midhmi/core/imu.hpp"

namespace midhmi::io {

struct ImuCsvOptions {
  /// Name of the 0/1 stationarity column; read into ImuSample::stationary_label when present.
  std::string stationary_column = "stationary";
  bool require_stationary = false;  ///< error when the stationarity column is absent
  bool require_quaternion = false;  ///< error when qw..qz are absent
  bool require_positions = false;   ///< error when px..pz are absent
};

struct ImuCsv {
  std::string source;
  std::vector<ImuSample> samples;
  std::vector<Quatd> imuworld_q_body;           ///< empty when the file has no quaternion
  std::vector<Eigen::Vector3d> positions;       ///< empty when the file has no px, py, pz
  bool has_stationary = false;
  double rate_hz = 0.0;                         ///< from the median sample interval
};

/// Reads and validates the file; InputError names file, line and column.
ImuCsv read_imu_csv(const std::filesystem::path& path, const ImuCsvOptions& options = {});

}  // namespace midhmi::io
