#pragma once
// The simulated forearm: the muscles under the armband, where they sit and
// how strongly each electrode sees each of them. A subject is one draw of
// this anatomy; a session adds how the armband was put on.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "midhmi/core/random.hpp"
#include "midhmi/sim/profiles.hpp"

namespace midhmi::sim {

/// One muscle (or muscle group) under the armband. Angles around the
/// forearm are measured from the dorsal midline towards the radial side;
/// z runs along the forearm (mm, towards the hand).
struct Muscle {
  std::string name;
  double angle_deg;      ///< centre around the forearm
  double z_mm;           ///< centre along the forearm, relative to the first electrode ring
  double depth_mm;       ///< below the skin
  double width_mm;       ///< spread of its fibres around the forearm
  double amplitude_uv;   ///< surface amplitude at full activation right above it
  bool wrist_muscle;     ///< a wrist flexor/extensor/rotator rather than a finger muscle
};

/// The ten muscle groups the simulator uses, in a typical forearm.
const std::vector<Muscle>& forearm_muscles();

/// A subject: anatomy, size, and the gains of their skin and muscles.
struct Subject {
  int id = 0;
  double circumference_mm = 255.0;
  std::vector<Muscle> muscles;
  double force_gain = 1.0;  ///< how much activation this subject needs per newton
};

/// A session: how the armband sits on this day.
struct Donning {
  double rotation_deg = 0.0;          ///< armband turned around the forearm
  double shift_mm = 0.0;              ///< along the forearm
  Eigen::VectorXd electrode_gain;     ///< per channel (skin contact, drift)
};

Subject draw_subject(int id, Rng& rng);
Donning draw_donning(const DeviceProfile& device, Rng& rng);

/// Gains electrode x muscle for a forearm rotation (pronation positive):
/// the muscles turn under the skin by part of the rotation, which is what
/// makes one gesture look different at different wrist angles.
Eigen::MatrixXd electrode_gains(const DeviceProfile& device, const Subject& subject, const Donning& donning,
                                double pronation_rad);

}  // namespace midhmi::sim
