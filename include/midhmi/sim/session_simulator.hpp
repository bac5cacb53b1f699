#pragma once
// A simulator of MI-DHMI sessions with exact ground truth (docs/simulator.md):
// sEMG from the forearm's muscles as seen by the armband, hand and forearm
// IMUs, motion capture of the hand and a grasp-force sensor, following the
// paper's protocol. Synthetic data for demos, tests and benchmarks: it has
// the structure of the real problem (muscle synergies, wrist rotation
// moving muscles under the electrodes, subject and session differences),
// not its every detail.
#include <cstdint>
#include <string>
#include <vector>

#include "midhmi/io/recording.hpp"
#include "midhmi/sim/anatomy.hpp"
#include "midhmi/sim/profiles.hpp"
#include "midhmi/sim/session_plan.hpp"

namespace midhmi::sim {

struct SimulationOptions {
  DeviceProfile device = midhmi_profile();
  PlanOptions plan;
  std::uint64_t seed = 7;
  // IMUs (LPMS-B2 class)
  double acc_noise_std = 0.02;     ///< m/s^2 per sample
  double gyro_noise_std = 0.004;   ///< rad/s per sample
  double acc_bias_std = 0.03;      ///< m/s^2, drawn per session
  double gyro_bias_std = 0.003;    ///< rad/s, drawn per session
  double quat_noise_deg = 0.2;     ///< on-board orientation noise
  // References
  double mocap_position_noise_m = 3e-4;
  double mocap_angle_noise_deg = 0.2;
  double force_noise_n = 0.1;
  double tone = 0.02;              ///< resting muscle activation
  // Electrode DC offsets, as many monopolar HD-sEMG amplifiers deliver:
  // each channel's offset drawn per session uniformly in [min, max] (uV),
  // from a stream of its own, so that the rest of the session is the same
  // with or without them. 0, 0: none.
  double emg_dc_offset_min_uv = 0.0, emg_dc_offset_max_uv = 0.0;
};

/// One session of one subject. Deterministic in (options.seed, subject.id, session).
io::Recording simulate_session(const SimulationOptions& options, const Subject& subject, int session);

/// The subject of a study: drawn from (seed, id) alone, so that every
/// session of a subject shares one anatomy.
Subject study_subject(std::uint64_t seed, int id);

/// Session and subject names as written in recordings: "S01", "session3".
std::string subject_name(int id);
std::string session_name(int session);

}  // namespace midhmi::sim
