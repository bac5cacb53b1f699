#include "midhmi/report/decoded_csv.hpp"

#include <cmath>

#include "midhmi/core/error.hpp"
#include "midhmi/report/html.hpp"

namespace midhmi::report {

const std::vector<std::string>& decoded_columns() {
  static const std::vector<std::string> columns = {
      "t",       "window",  "valid",   "predicted", "gesture", "force_estimate", "grip_force", "pose_valid", "hand_px",
      "hand_py", "hand_pz", "hand_qw", "hand_qx",   "hand_qy", "hand_qz"};
  return columns;
}

std::vector<eval::DecodedWindow> DecodedSession::windows() const {
  std::vector<eval::DecodedWindow> out(size());
  for (std::size_t i = 0; i < size(); ++i) {
    auto& w = out[i];
    const auto r = Eigen::Index(i);
    w.t = t[i];
    w.window = window[i];
    w.valid = valid[i];
    w.predicted = predicted[i];
    w.gesture_valid = window[i] >= 0 && predicted[i] >= 0;  // the networks ran exactly when there is an arg-max
    w.gesture = gesture[i];
    w.force_estimate = force_estimate[i];
    w.grip_force = grip_force[i];
    w.pose_valid = pose_valid[i];
    w.position = hand_position.row(r).transpose();
    w.orientation = Quatd::from_wxyz(hand_orientation(r, 0), hand_orientation(r, 1), hand_orientation(r, 2),
                                     hand_orientation(r, 3));
    w.target = robot_position.row(r).transpose();
  }
  return out;
}

DecodedSession decoded_from_table(const io::CsvTable& table) {
  const std::string& src = table.source();
  std::string missing;
  for (const auto& c : decoded_columns())
    if (!table.has_column(c)) missing += (missing.empty() ? "'" : ", '") + c + "'";
  if (!missing.empty())
    throw InputError(src + ": no column " + missing +
                     " (a table from `midhmi decode --out` has t, window, valid, flags, predicted, gesture, p_<class>..., "
                     "force_estimate, grip_force, pose_valid, hand_p*, hand_q*, ...)");
  DecodedSession d;
  d.source = src;
  for (const auto& h : table.header())
    if (h.size() > 2 && h.compare(0, 2, "p_") == 0) d.classes.push_back(h.substr(2));
  if (d.classes.empty()) throw InputError(src + ": no p_<class> column: the class names are not known");
  if (table.rows() == 0) throw InputError(src + ": no rows (the decode produced no window)");
  table.require_increasing("t");
  const std::size_t n = table.rows();
  const auto col = [&](const char* name) { return table.column_index(name); };
  const std::size_t ct = col("t"), cw = col("window"), cv = col("valid"), cp = col("predicted"), cg = col("gesture"),
                    cf = col("force_estimate"), cgrip = col("grip_force"), cpv = col("pose_valid");
  const std::size_t cpos[3] = {col("hand_px"), col("hand_py"), col("hand_pz")};
  const std::size_t cq[4] = {col("hand_qw"), col("hand_qx"), col("hand_qy"), col("hand_qz")};
  d.hand_position.resize(Eigen::Index(n), 3);
  d.hand_orientation.resize(Eigen::Index(n), 4);
  d.robot_position = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>::Zero(Eigen::Index(n), 3);
  const bool has_target = table.has_column("robot_px") && table.has_column("robot_py") && table.has_column("robot_pz");
  const int k = int(d.classes.size());
  for (std::size_t i = 0; i < n; ++i) {
    // A class column holds an index into the p_<class> columns; anything
    // else means the table was edited or comes from another program.
    auto index = [&](std::size_t c, const char* name, int lo) {
      const double v = table.value(i, c);
      if (v != std::floor(v) || v < lo || v >= k)
        throw InputError(src + ":" + std::to_string(table.line_of(i)) + ": column '" + name + "': " +
                         format_value(v, 6) + " is not a class index (the table has " + std::to_string(k) +
                         " p_<class> columns)");
      return int(v);
    };
    d.t.push_back(table.value(i, ct));
    d.window.push_back(long(table.value(i, cw)));
    d.valid.push_back(table.value(i, cv) != 0);
    d.predicted.push_back(index(cp, "predicted", -1));
    d.gesture.push_back(index(cg, "gesture", 0));
    d.force_estimate.push_back(table.value(i, cf));
    d.grip_force.push_back(table.value(i, cgrip));
    d.pose_valid.push_back(table.value(i, cpv) != 0);
    for (int a = 0; a < 3; ++a) d.hand_position(Eigen::Index(i), a) = table.value(i, cpos[a]);
    for (int a = 0; a < 4; ++a) d.hand_orientation(Eigen::Index(i), a) = table.value(i, cq[a]);
    if (has_target)
      for (int a = 0; a < 3; ++a) d.robot_position(Eigen::Index(i), a) = table.value(i, col(std::string("robot_p").append(1, "xyz"[a]).c_str()));
  }
  return d;
}

DecodedSession read_decoded(const std::filesystem::path& path) { return decoded_from_table(io::CsvTable::read(path)); }

}  // namespace midhmi::report
