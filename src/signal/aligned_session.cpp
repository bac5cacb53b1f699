#include "midhmi/signal/aligned_session.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include "midhmi/core/error.hpp"
#include "midhmi/signal/session_aligner.hpp"

namespace midhmi::signal {
namespace {

std::string present(const io::Recording& r) {
  std::string s;
  auto add = [&](bool has, const char* name) {
    if (has) s += (s.empty() ? "" : ", ") + std::string(name);
  };
  add(r.emg.has_value(), "emg");
  add(r.hand_imu.has_value(), "hand_imu");
  add(r.forearm_imu.has_value(), "forearm_imu");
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
  if (!o.preprocessing.empty() && std::abs(o.preprocessing.rate_hz() - emg.rate_hz) > 1e-6 * emg.rate_hz)
    throw InputError(source + ": stream 'emg' is at " + std::to_string(emg.rate_hz) + " Hz, the preprocessing was designed for " +
                     std::to_string(o.preprocessing.rate_hz()) + " Hz");
  if (o.need_wrist) {
    if (!r.hand_imu || !r.hand_imu->has_quat()) missing(source, r, "no orientation stream 'hand_imu/quat' (needed for the wrist quaternion)");
    if (!r.forearm_imu || !r.forearm_imu->has_quat())
      missing(source, r, "no orientation stream 'forearm_imu/quat' (needed for the wrist quaternion)");
  }
  AlignedSession s;
  s.subject = r.subject;
  s.session = r.session;
  s.rate_hz = emg.rate_hz;
  s.t = emg.t;
  const std::size_t n = s.t.size();
  s.valid.assign(n, 1);
  s.emg.resize(Eigen::Index(n), emg.channels());
  s.wrist.resize(Eigen::Index(n), 4);

  // The sEMG and both IMUs' orientations through the streaming alignment,
  // in time order as a live session delivers them (on equal times the
  // sEMG first, then the hand, then the forearm: the order of the Decoder's
  // recording player), so that these are the Decoder's windows exactly.
  signal::SessionAlignerConfig c;
  c.channels = emg.channels();
  c.rate_hz = emg.rate_hz;
  c.preprocessing = o.preprocessing;
  c.wrist = o.wrist;
  c.q_offset = o.q_offset;
  c.max_gap_s = o.max_gap_s;
  c.need_wrist = o.need_wrist;
  c.imu_wait_s = o.imu_wait_s;
  SessionAligner aligner(c);
  const auto keep = [&](long k) {
    const AlignedSample& a = aligner.sample(k);
    s.emg.row(Eigen::Index(k)) = a.emg.transpose();
    s.wrist.row(Eigen::Index(k)) = a.wrist.transpose();
    s.valid[std::size_t(k)] = a.valid;
  };
  const io::ImuStream* hand = o.need_wrist ? &*r.hand_imu : nullptr;
  const io::ImuStream* fore = o.need_wrist ? &*r.forearm_imu : nullptr;
  const auto quat = [](const io::ImuStream& m, std::size_t i) {
    const Eigen::Index k = Eigen::Index(i);
    return Quatd::from_unit_wxyz(m.quat(k, 0), m.quat(k, 1), m.quat(k, 2), m.quat(k, 3)).renormalized();
  };
  const std::size_t nh = hand ? hand->size() : 0, nf = fore ? fore->size() : 0;
  std::size_t ie = 0, ih = 0, iff = 0;
  double newest = -std::numeric_limits<double>::infinity();
  while (ie < n || ih < nh || iff < nf) {
    const double te = ie < n ? emg.t[ie] : INFINITY;
    const double th = ih < nh ? hand->t[ih] : INFINITY;
    const double tf = iff < nf ? fore->t[iff] : INFINITY;
    double t;
    if (te <= th && te <= tf) {
      t = te;
      aligner.push_emg(t, std::span<const float>(emg.data.row(Eigen::Index(ie)).data(), std::size_t(emg.channels())), keep);
      ++ie;
    } else if (th <= tf) {
      t = th;
      aligner.push_hand(t, quat(*hand, ih++));
    } else {
      t = tf;
      aligner.push_forearm(t, quat(*fore, iff++));
    }
    newest = std::max(newest, t);
    aligner.advance(newest, keep);
  }
  aligner.advance(std::numeric_limits<double>::infinity(), keep);
  s.gaps = find_gaps("emg", s.t, o.max_gap_s);
  if (o.need_wrist) {
    for (const auto* m : {hand, fore}) {
      const auto g = find_gaps(m == hand ? "hand_imu" : "forearm_imu", m->t, o.max_gap_s);
      s.gaps.insert(s.gaps.end(), g.begin(), g.end());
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
