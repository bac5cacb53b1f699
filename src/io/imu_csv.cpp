#include "midhmi/io/imu_csv.hpp"

#include <algorithm>

#include "midhmi/core/error.hpp"
#include "midhmi/core/statistics.hpp"
#include "midhmi/io/csv.hpp"

namespace midhmi::io {

ImuCsv read_imu_csv(const std::filesystem::path& path, const ImuCsvOptions& options) {
  const CsvTable table = CsvTable::read(path);
  ImuCsv out;
  out.source = table.source();
  const std::size_t t = table.column_index("t");
  const std::size_t acc[3] = {table.column_index("ax"), table.column_index("ay"), table.column_index("az")};
  const std::size_t gyr[3] = {table.column_index("gx"), table.column_index("gy"), table.column_index("gz")};
  table.require_increasing("t");
  if (table.rows() < 2) throw InputError(table.source() + ": needs at least two samples, has " + std::to_string(table.rows()));

  const bool has_quat = table.has_column("qw") || table.has_column("qx") || table.has_column("qy") || table.has_column("qz");
  if (options.require_quaternion || has_quat) {
    // Any of the four present means all four are required.
    for (const char* c : {"qw", "qx", "qy", "qz"}) table.column_index(c);
  }
  out.has_stationary = table.has_column(options.stationary_column);
  if (options.require_stationary && !out.has_stationary) table.column_index(options.stationary_column);
  const bool has_pos = table.has_column("px") || table.has_column("py") || table.has_column("pz");
  if (options.require_positions || has_pos) {
    for (const char* c : {"px", "py", "pz"}) table.column_index(c);
  }

  out.samples.resize(table.rows());
  for (std::size_t r = 0; r < table.rows(); ++r) {
    ImuSample& s = out.samples[r];
    s.t = table.value(r, t);
    s.acc = Eigen::Vector3d(table.value(r, acc[0]), table.value(r, acc[1]), table.value(r, acc[2]));
    s.gyro = Eigen::Vector3d(table.value(r, gyr[0]), table.value(r, gyr[1]), table.value(r, gyr[2]));
    if (out.has_stationary) {
      const double v = table.value(r, table.column_index(options.stationary_column));
      if (v != 0.0 && v != 1.0) {
        throw InputError(table.source() + ":" + std::to_string(table.line_of(r)) + ": column '" +
                         options.stationary_column + "': " + std::to_string(v) + " is not 0 or 1");
      }
      s.stationary_label = static_cast<std::int8_t>(v);
    }
  }
  if (has_quat) {
    const std::size_t q[4] = {table.column_index("qw"), table.column_index("qx"), table.column_index("qy"),
                              table.column_index("qz")};
    out.imuworld_q_body.reserve(table.rows());
    for (std::size_t r = 0; r < table.rows(); ++r) {
      auto quat = Quatd::try_from_wxyz(table.value(r, q[0]), table.value(r, q[1]), table.value(r, q[2]), table.value(r, q[3]));
      if (!quat) {
        throw InputError(table.source() + ":" + std::to_string(table.line_of(r)) +
                         ": columns 'qw, qx, qy, qz': zero-norm quaternion");
      }
      out.imuworld_q_body.push_back(*quat);
    }
  }
  if (has_pos) {
    const std::size_t p[3] = {table.column_index("px"), table.column_index("py"), table.column_index("pz")};
    out.positions.reserve(table.rows());
    for (std::size_t r = 0; r < table.rows(); ++r)
      out.positions.emplace_back(table.value(r, p[0]), table.value(r, p[1]), table.value(r, p[2]));
  }
  std::vector<double> dts(table.rows() - 1);
  for (std::size_t r = 1; r < table.rows(); ++r) dts[r - 1] = out.samples[r].t - out.samples[r - 1].t;
  out.rate_hz = 1.0 / percentile_in_place(dts, 0.5);
  return out;
}

}  // namespace midhmi::io
