#include "midhmi/signal/aligned_session.hpp"

#include "midhmi/core/error.hpp"

namespace midhmi::signal {
namespace {

std::string present(const io::Recording& r) {
  std::string s;
  auto add = [&](bool has, const char* name) {
    if (has) s += (s.empty() ? "" : ", ") + std::string(name);
  };
  add(r.emg.has_value(), "emg");
  add(r.imu_hand.has_value(), "imu_hand");
  add(r.imu_forearm.has_value(), "imu_forearm");
  add(r.force.has_value(), "force");
  add(r.mocap.has_value(), "mocap");
  add(r.labels.has_value(), "labels");
  return s.empty() ? "none" : s;
}

[[noreturn]] void missing(const std::string& source, const io::Recording& r, const std::string& what) {
  throw InputError(source + ": " + what + " (the recording has " + present(r) + ")");
}

}  // namespace

AlignedSession align_session(const io::Recording& r, const AlignOptions& o, const std::string& source) {
  if (!r.emg || r.emg->size() == 0) missing(source, r, "no stream 'emg'");
  const io::EmgStream& emg = *r.emg;
  AlignedSession s;
  s.subject = r.subject;
  s.session = r.session;
  s.rate_hz = emg.rate_hz;
  s.t = emg.t;
  const std::size_t n = s.t.size();
  s.valid.assign(n, 1);

  // sEMG, filtered causally, the filters started in the steady state of the
  // first sample (an electrode's DC offset would otherwise ring through the
  // band-pass at the offset's amplitude).
  s.emg = emg.data;
  if (!o.preprocessing.empty()) {
    if (std::abs(o.preprocessing.rate_hz() - emg.rate_hz) > 1e-6 * emg.rate_hz)
      throw InputError(source + ": stream 'emg' is at " + std::to_string(emg.rate_hz) + " Hz, the preprocessing was designed for " +
                       std::to_string(o.preprocessing.rate_hz()) + " Hz");
    auto filter = o.preprocessing.make_filter(emg.channels());
    Eigen::VectorXd x(emg.channels());
    for (std::size_t k = 0; k < n; ++k) {
      x = emg.data.row(Eigen::Index(k)).cast<double>().transpose();
      if (k == 0) filter.start_steady(x);
      filter.process(x);
      s.emg.row(Eigen::Index(k)) = x.cast<float>().transpose();
    }
  }
  for (std::size_t k = 1; k < n; ++k) {
    if (s.t[k] - s.t[k - 1] > o.max_gap_s) {
      s.gaps.push_back({"emg", s.t[k - 1], s.t[k]});
      s.valid[k] = 0;  // the first sample after an sEMG gap starts a discontinuity
    }
  }

  // Wrist quaternion from the hand and forearm IMUs' orientations.
  s.wrist = io::Rows<float>::Zero(Eigen::Index(n), 4);
  s.wrist.col(0).setOnes();
  if (o.need_wrist) {
    if (!r.imu_hand || !r.imu_hand->has_quat()) missing(source, r, "no orientation stream 'imu_hand/quat' (needed for the wrist quaternion)");
    if (!r.imu_forearm || !r.imu_forearm->has_quat())
      missing(source, r, "no orientation stream 'imu_forearm/quat' (needed for the wrist quaternion)");
    const Resampled hand = resample_slerp("imu_hand", r.imu_hand->t, r.imu_hand->quat, s.t, o.max_gap_s);
    const Resampled fore = resample_slerp("imu_forearm", r.imu_forearm->t, r.imu_forearm->quat, s.t, o.max_gap_s);
    s.gaps.insert(s.gaps.end(), hand.gaps.begin(), hand.gaps.end());
    s.gaps.insert(s.gaps.end(), fore.gaps.begin(), fore.gaps.end());
    WristOrientation<double> wrist(o.wrist);
    for (std::size_t k = 0; k < n; ++k) {
      if (!hand.valid[k] || !fore.valid[k]) {
        s.valid[k] = 0;
        continue;
      }
      const Eigen::Index i = Eigen::Index(k);
      const Quatd h = Quatd::from_unit_wxyz(hand.values(i, 0), hand.values(i, 1), hand.values(i, 2), hand.values(i, 3));
      const Quatd f = Quatd::from_unit_wxyz(fore.values(i, 0), fore.values(i, 1), fore.values(i, 2), fore.values(i, 3));
      // The neutral pose is the first sample both IMUs cover.
      const Quatd q = wrist(apply_offset(o.q_offset, f), apply_offset(o.q_offset, h));
      s.wrist.row(i) << float(q.w()), float(q.x()), float(q.y()), float(q.z());
    }
  }

  // Force.
  if (r.force) {
    io::Rows<double> v(Eigen::Index(r.force->size()), 1);
    for (std::size_t k = 0; k < r.force->size(); ++k) v(Eigen::Index(k), 0) = r.force->value[k];
    // A force sensor at 10 Hz has 0.1 s between samples: its own gaps are judged against twice its period.
    const double force_gap = std::max(o.max_gap_s, 2.0 / r.force->rate_hz);
    const Resampled f = resample_linear("force", r.force->t, v, s.t, force_gap);
    s.gaps.insert(s.gaps.end(), f.gaps.begin(), f.gaps.end());
    s.force.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      s.force[k] = float(f.values(Eigen::Index(k), 0));
      if (o.need_force && !f.valid[k]) s.valid[k] = 0;
    }
  } else if (o.need_force) {
    missing(source, r, "no stream 'force'");
  }

  // Labels.
  s.gesture.assign(n, -1);
  if (r.labels) {
    s.gesture_names = r.labels->names;
    std::size_t j = 0;
    for (std::size_t k = 0; k < n; ++k) {
      // Intervals are in time order in every file midhmi writes; fall back to a search otherwise.
      while (j < r.labels->size() && r.labels->t_end[j] <= s.t[k]) ++j;
      if (j < r.labels->size() && s.t[k] >= r.labels->t_start[j] && s.t[k] < r.labels->t_end[j]) s.gesture[k] = r.labels->gesture[j];
      else s.gesture[k] = r.labels->at(s.t[k]);
    }
  }
  return s;
}

}  // namespace midhmi::signal
