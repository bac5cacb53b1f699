#pragma once
// The streaming alignment of a session onto the sEMG clock: what the
// networks read, sample by sample, as the samples arrive. It admits sEMG
// samples and IMU orientations in any interleaving, runs the model's causal
// filters on the sEMG, marks gaps, keeps each IMU's recent orientations and
// composes the wrist quaternion for every sEMG sample once both IMUs cover
// its time (or gives the sample up as invalid when they cannot).
//
// It is the only implementation of this: the Decoder runs it live, and
// align_session (training, offline evaluation) runs a recording through it
// in time order, so that training, `midhmi decode` and `midhmi serve`
// compute the same windows by construction.
//
//   aligner.push_emg(t, x);                 // filtered, waits for the IMUs
//   aligner.push_hand(t, imuworld_q_hand);  // orientations, any order between streams
//   aligner.push_forearm(t, imuworld_q_forearm);
//   aligner.advance(now, [&](long i) { use(aligner.sample(i)); });  // finalised, in order
//
// Memory is fixed at construction; after it nothing allocates.
#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <span>

#include "midhmi/core/ring_buffer.hpp"
#include "midhmi/geometry/frames.hpp"
#include "midhmi/signal/preprocessing.hpp"
#include "midhmi/signal/quaternion_history.hpp"

namespace midhmi::signal {

/// What the aligner needs: channels, rate, preprocessing, wrist form, limits and history sizes.
struct SessionAlignerConfig {
  /// sEMG channels.
  int channels = 0;
  double rate_hz = 0;                   ///< of the sEMG (the preprocessing must be designed for it)
  Preprocessing preprocessing;          ///< empty: raw sEMG
  /// How the wrist quaternion is formed.
  WristForm wrist = WristForm::relative;
  Quatd q_offset;                       ///< world_q_imuworld, applied to both IMUs before the wrist is formed
  double max_gap_s = 0.05;              ///< longer gaps in any stream invalidate the samples they cover
  bool need_wrist = true;               ///< false: no IMU needed; the wrist stays the identity
  /// How long (in session time) an sEMG sample waits for the IMUs to reach
  /// it before it is given up as invalid. Never less than max_gap_s is
  /// used: a sample that an IMU gap within the limit can still cover is
  /// always waited for, so the result does not depend on arrival timing.
  double imu_wait_s = 0.1;
  /// Finalised samples kept to be read back (a window's length and step).
  std::size_t history = 1;
  std::size_t quaternion_history = 512;  ///< orientations kept per IMU
};

/// One sEMG sample on the sEMG clock, after alignment.
struct AlignedSample {
  /// Seconds, session clock.
  double t = 0;
  Eigen::VectorXf emg;                                  ///< after preprocessing
  Eigen::Vector4f wrist = Eigen::Vector4f(1, 0, 0, 0);  ///< canonical hand-in-forearm quaternion w, x, y, z
  bool valid = true;  ///< false after an sEMG gap, or where the IMUs do not cover it
};

/// The streaming alignment of a session onto the sEMG clock (the only one: live and offline).
class SessionAligner {
 public:
  /// ConfigError for a preprocessing designed for another rate, or no channels.
  explicit SessionAligner(const SessionAlignerConfig& config);

  /// An sEMG sample (config.channels values). The caller gives increasing
  /// times and the right channel count (the Decoder checks and rejects
  /// before). A sample that would need the slot of one still waiting gives
  /// the waiting ones up first (on_final is called for them).
  template <class OnFinal>
  void push_emg(double t, std::span<const float> x, OnFinal&& on_final) noexcept;
  /// An IMU orientation in the IMUs' common world; false (and ignored) for a
  /// time not after the stream's newest.
  bool push_hand(double t, const Quatd& imuworld_q_hand) noexcept { return hand_.push(t, imuworld_q_hand); }
  /// As push_hand, for the forearm IMU.
  bool push_forearm(double t, const Quatd& imuworld_q_forearm) noexcept { return forearm_.push(t, imuworld_q_forearm); }

  /// Finalises, in order, every waiting sEMG sample that the IMUs now
  /// cover, or that has waited longer than the wait limit at session time
  /// `now` (infinity: the streams have ended, decide everything), calling
  /// on_final(index) for each; sample(index) is then readable.
  template <class OnFinal>
  void advance(double now, OnFinal&& on_final) noexcept;

  /// Forgets everything: a new session (the filters, the neutral wrist pose,
  /// the histories); indices start again at 0.
  void reset() noexcept;

  /// sEMG samples pushed since construction or reset.
  long pushed() const noexcept { return samples_.next_index(); }
  /// sEMG samples finalised so far.
  long finalised() const noexcept { return finalised_; }
  /// A finalised sample still held (the newest `history` of them are).
  const AlignedSample& sample(long index) const noexcept { return samples_.at_index(index); }
  /// sEMG gaps longer than max_gap_s seen so far.
  long emg_gaps() const noexcept { return emg_gaps_; }
  /// As constructed.
  const SessionAlignerConfig& config() const noexcept { return config_; }

 private:
  bool finalise_next(double now) noexcept;

  SessionAlignerConfig config_;
  double wait_s_;
  std::size_t max_waiting_;
  SosFilter<double> filter_;
  bool filtering_;
  Eigen::VectorXd filter_io_;
  RingBuffer<AlignedSample> samples_;
  QuaternionHistory hand_, forearm_;
  WristOrientation<double> wrist_;
  long finalised_ = 0, emg_gaps_ = 0;
  double last_emg_t_ = 0;
};

template <class OnFinal>
void SessionAligner::push_emg(double t, std::span<const float> x, OnFinal&& on_final) noexcept {
  while (pushed() - finalised_ >= long(max_waiting_)) {  // no slot left for waiting: decide the oldest now
    finalise_next(std::numeric_limits<double>::infinity());
    on_final(finalised_ - 1);
  }
  const bool first = pushed() == 0;
  AlignedSample& s = samples_.push_back();
  if (filtering_) {
    for (int c = 0; c < config_.channels; ++c) filter_io_[c] = x[std::size_t(c)];
    // The filters start in the steady state of the first sample (as
    // scipy.signal.sosfilt_zi): an electrode's DC offset would otherwise
    // ring through the band-pass at the offset's amplitude.
    if (first) filter_.start_steady(filter_io_);
    filter_.process(filter_io_);
    for (int c = 0; c < config_.channels; ++c) s.emg[c] = float(filter_io_[c]);
  } else {
    for (int c = 0; c < config_.channels; ++c) s.emg[c] = x[std::size_t(c)];
  }
  s.t = t;
  s.valid = !(pushed() > 1 && t - last_emg_t_ > config_.max_gap_s);  // the first sample after an sEMG gap
  if (!s.valid) ++emg_gaps_;
  last_emg_t_ = t;
}

template <class OnFinal>
void SessionAligner::advance(double now, OnFinal&& on_final) noexcept {
  while (finalised_ < pushed() && finalise_next(now)) on_final(finalised_ - 1);
}

}  // namespace midhmi::signal
