#pragma once
// A session on the sEMG clock: what the networks read, sample by sample.
// The sEMG and the IMU orientations go through signal::SessionAligner, the
// streaming alignment the Decoder runs live, in time order: the sEMG is
// filtered by the model's preprocessing (causal,
// started in the steady state of the session's first sample), the IMUs' orientations
// are interpolated by slerp at the sEMG times and the wrist quaternion is
// formed per sample, sign-canonical. So a recording's windows here are the
// Decoder's windows of the same recording, bit for bit. The force is
// resampled linearly and the labels are looked up at the sEMG times.
#include <optional>
#include <string>
#include <vector>

#include "midhmi/geometry/frames.hpp"
#include "midhmi/io/recording.hpp"
#include "midhmi/signal/preprocessing.hpp"
#include "midhmi/signal/resample.hpp"

namespace midhmi::signal {

/// How a recording is aligned onto the sEMG clock (as a model file says).
struct AlignOptions {
  Preprocessing preprocessing;          ///< empty: raw sEMG
  /// How the wrist quaternion is formed.
  WristForm wrist = WristForm::relative;
  Quatd q_offset;                       ///< world_q_imuworld (matters for the paper's form only)
  double max_gap_s = 0.05;              ///< longer gaps in any stream invalidate the samples they cover
  double imu_wait_s = 0.1;              ///< as the Decoder's watchdog: how long a sample waits for the IMUs
  bool need_wrist = true;               ///< false: no IMU needed (emg_only models); wrist stays identity
  bool need_force = false;              ///< true: the recording must have a force stream
};

/// A recording on the sEMG clock, one row per sEMG sample: what the networks are trained and evaluated on.
struct AlignedSession {
  /// The recording's subject and session names.
  ///@{
  std::string subject, session;
  ///@}
  /// Hz, the sEMG's.
  double rate_hz = 0;
  /// Seconds, one per sEMG sample.
  std::vector<double> t;
  io::Rows<float> emg;                  ///< N x C, after preprocessing, microvolts (or the device's units)
  io::Rows<float> wrist;                ///< N x 4, canonical hand-in-forearm quaternion (identity without IMUs)
  std::vector<float> force;             ///< N, newtons (empty without a force stream)
  std::vector<int> gesture;             ///< N, label index, -1 where unlabelled
  std::vector<std::uint8_t> valid;      ///< N, 0 where a needed stream is missing or in a gap
  /// What gesture indexes.
  std::vector<std::string> gesture_names;
  std::vector<Gap> gaps;                ///< reported, never filled
  /// sEMG samples.
  std::size_t size() const noexcept { return t.size(); }
  /// sEMG channels.
  int channels() const noexcept { return int(emg.cols()); }
  /// The recording had a force stream.
  bool has_force() const noexcept { return !force.empty(); }
};

/// InputError naming the recording and the stream when one that `options`
/// needs is missing.
AlignedSession align_session(const io::Recording& recording, const AlignOptions& options,
                             const std::string& source = "recording");

}  // namespace midhmi::signal
