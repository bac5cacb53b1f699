#include "midhmi/eval/session_calibration.hpp"

#include "midhmi/calib/calibration.hpp"

namespace midhmi::eval {
namespace {

calib::OrientationSeries first_seconds(const std::vector<double>& t, const io::Rows<double>& q, double seconds) {
  calib::OrientationSeries s;
  for (std::size_t k = 0; k < t.size() && t[k] - t.front() <= seconds; ++k) {
    const auto i = Eigen::Index(k);
    s.t.push_back(t[k]);
    s.q.push_back(Quatd::from_wxyz(q(i, 0), q(i, 1), q(i, 2), q(i, 3)));
  }
  return s;
}

}  // namespace

std::optional<Quatd> session_q_offset(const io::Recording& r, double seconds) {
  if (!r.hand_imu || !r.hand_imu->has_quat() || !r.mocap || r.mocap->size() == 0) return std::nullopt;
  return calib::calibrate(first_seconds(r.hand_imu->t, r.hand_imu->quat, seconds), first_seconds(r.mocap->t, r.mocap->quat, seconds))
      .q_offset;
}

}  // namespace midhmi::eval
