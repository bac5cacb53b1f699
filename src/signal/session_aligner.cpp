#include "midhmi/signal/session_aligner.hpp"

#include <algorithm>
#include <cmath>

#include "midhmi/core/error.hpp"

namespace midhmi::signal {
namespace {

AlignedSample slot_of(int channels) {
  AlignedSample s;
  s.emg = Eigen::VectorXf::Zero(std::max(channels, 1));
  return s;
}

}  // namespace

SessionAligner::SessionAligner(const SessionAlignerConfig& config)
    : config_(config),
      wait_s_(std::max(config.imu_wait_s, config.max_gap_s)),
      // Samples wait for the IMUs for up to the wait limit; room for twice
      // that (an IMU's samples arrive in bursts), and a margin.
      max_waiting_(std::size_t(std::ceil(2 * std::max(config.imu_wait_s, config.max_gap_s) * config.rate_hz)) + 64),
      filtering_(!config.preprocessing.empty()),
      samples_(config.history + max_waiting_, slot_of(config.channels)),
      hand_(config.quaternion_history),
      forearm_(config.quaternion_history),
      wrist_(config.wrist) {
  if (config.channels <= 0) throw ConfigError("session alignment: no sEMG channels");
  if (!(config.rate_hz > 0)) throw ConfigError("session alignment: the sEMG rate must be positive");
  if (filtering_) {
    if (std::abs(config.preprocessing.rate_hz() - config.rate_hz) > 1e-6 * config.rate_hz)
      throw ConfigError("the preprocessing is designed for " + std::to_string(config.preprocessing.rate_hz()) + " Hz, the sEMG is at " +
                        std::to_string(config.rate_hz) + " Hz");
    filter_ = config.preprocessing.make_filter(config.channels);
  }
  filter_io_.resize(config.channels);
}

bool SessionAligner::finalise_next(double now) noexcept {
  AlignedSample& s = samples_.at_index(finalised_);
  if (config_.need_wrist) {
    Quatd imuworld_q_hand, imuworld_q_forearm;
    const auto ch = hand_.at(s.t, config_.max_gap_s, imuworld_q_hand);
    const auto cf = forearm_.at(s.t, config_.max_gap_s, imuworld_q_forearm);
    // Wait for the IMUs while they may still deliver; give up after the wait limit.
    const bool hand_waiting = ch == QuaternionHistory::Cover::not_yet && now - s.t <= wait_s_;
    const bool forearm_waiting = cf == QuaternionHistory::Cover::not_yet && now - s.t <= wait_s_;
    if (hand_waiting || forearm_waiting) return false;
    if (ch == QuaternionHistory::Cover::yes && cf == QuaternionHistory::Cover::yes) {
      // The neutral pose is the first sample both IMUs cover.
      const Quatd q = wrist_(apply_offset(config_.q_offset, imuworld_q_forearm), apply_offset(config_.q_offset, imuworld_q_hand));
      s.wrist << float(q.w()), float(q.x()), float(q.y()), float(q.z());
    } else {
      s.valid = false;
      s.wrist << 1.0f, 0.0f, 0.0f, 0.0f;
    }
  } else {
    s.wrist << 1.0f, 0.0f, 0.0f, 0.0f;
  }
  ++finalised_;
  return true;
}

void SessionAligner::reset() noexcept {
  filter_.reset();
  samples_.reset();
  hand_.clear();
  forearm_.clear();
  wrist_.reset();
  finalised_ = 0;
  emg_gaps_ = 0;
  last_emg_t_ = 0;
}

}  // namespace midhmi::signal
