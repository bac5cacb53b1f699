#include "midhmi/sim/anatomy.hpp"

#include <cmath>

namespace midhmi::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

double wrap_deg(double a) { return std::remainder(a, 360.0); }

}  // namespace

const std::vector<Muscle>& forearm_muscles() {
  // Positions after standard anatomy atlases (dorsal 0 deg, radial 90, volar 180, ulnar 270),
  // simplified to one centre per group.
  static const std::vector<Muscle> m = {
      {"extensor digitorum", 10, 25, 5, 16, 320, false},
      {"extensor carpi ulnaris", -45, 20, 5, 12, 260, true},
      {"extensor carpi radialis", 60, 10, 6, 14, 280, true},
      {"thumb extensors and abductor", 100, 40, 7, 12, 200, false},
      {"pronator teres / supinator", 125, 0, 12, 18, 180, true},
      {"flexor pollicis longus", 145, 35, 10, 12, 220, false},
      {"flexor carpi radialis", 160, 10, 5, 12, 260, true},
      {"flexor digitorum superficialis", 185, 25, 7, 18, 360, false},
      {"flexor digitorum profundus", 215, 30, 12, 18, 300, false},
      {"flexor carpi ulnaris", 245, 15, 5, 12, 280, true},
  };
  return m;
}

Subject draw_subject(int id, Rng& rng) {
  auto n = [&] { return rng.normal(); };
  auto u = [&] { return rng.uniform(); };
  Subject s;
  s.id = id;
  s.circumference_mm = 230.0 + 50.0 * u();
  s.force_gain = 0.8 + 0.4 * u();
  s.muscles = forearm_muscles();
  for (auto& m : s.muscles) {
    m.angle_deg += 8.0 * n();
    m.z_mm += 5.0 * n();
    m.depth_mm *= 0.8 + 0.4 * u();
    m.width_mm *= 0.8 + 0.4 * u();
    m.amplitude_uv *= 0.7 + 0.6 * u();
  }
  return s;
}

Donning draw_donning(const DeviceProfile& device, Rng& rng) {
  auto n = [&] { return rng.normal(); };
  Donning d;
  d.rotation_deg = 5.0 * n();
  d.shift_mm = 3.0 * n();
  d.electrode_gain.resize(device.channels());
  for (int c = 0; c < device.channels(); ++c) d.electrode_gain[c] = std::max(0.5, 1.0 + 0.08 * n());
  return d;
}

Eigen::MatrixXd electrode_gains(const DeviceProfile& device, const Subject& subject, const Donning& donning,
                                double pronation_rad) {
  // Muscles move under the skin by about a third of the forearm rotation
  // (the radius turns about the ulna; the skin and the armband follow less).
  const double muscle_turn_deg = 0.35 * pronation_rad * 180.0 / kPi;
  const double radius = subject.circumference_mm / (2.0 * kPi);
  Eigen::MatrixXd g(device.channels(), Eigen::Index(subject.muscles.size()));
  for (int ring = 0; ring < device.rings; ++ring) {
    for (int k = 0; k < device.per_ring; ++k) {
      const int c = ring * device.per_ring + k;
      const double e_angle = 360.0 * k / device.per_ring + donning.rotation_deg;
      const double e_z = ring * device.ring_pitch_mm + donning.shift_mm;
      for (std::size_t m = 0; m < subject.muscles.size(); ++m) {
        const Muscle& mu = subject.muscles[m];
        const double arc = radius * wrap_deg(e_angle - mu.angle_deg - muscle_turn_deg) * kPi / 180.0;
        const double dz = e_z - mu.z_mm;
        // A volume conductor seen from the skin: the potential of a source at
        // depth d falls off with distance (d^2 + r^2)^(-3/2); the width
        // spreads the source around the forearm.
        const double r2 = arc * arc / (1.0 + mu.width_mm * mu.width_mm / 100.0) + 0.25 * dz * dz;
        const double d2 = mu.depth_mm * mu.depth_mm;
        g(c, Eigen::Index(m)) = donning.electrode_gain[c] * std::pow(d2 / (d2 + r2), 1.5);
      }
    }
  }
  return g;
}

}  // namespace midhmi::sim
