// A robot-side program that links the runtime alone (midhmi::runtime):
// a header-only part (geometry), and a compiled one (a Decoder on a model
// file, fed a second of samples).
#include <iostream>
#include <midhmi/core/version.hpp>
#include <midhmi/decoder.hpp>
#include <midhmi/geometry/frames.hpp>
#include <midhmi/geometry/so3.hpp>
#include <vector>

int main(int argc, char** argv) {
  const midhmi::Quatd world_q_hand = midhmi::so3::exp(Eigen::Vector3d(0, 0, 0.5));
  const Eigen::Vector3d a_world = midhmi::world_from_body(world_q_hand, Eigen::Vector3d(1, 0, 0));
  std::cout << "midhmi " << midhmi::library_version() << " rotates x to (" << a_world.transpose() << ")\n";
  if (a_world.y() <= 0) return 1;
  if (argc < 2) return 0;
  // With a model file: one second of rest through the Decoder.
  midhmi::Decoder d = midhmi::Decoder::from_file(argv[1]);
  std::vector<float> emg(std::size_t(d.emg_channels()), 0.0f);
  const midhmi::Quatd level;
  midhmi::DecoderOutput out;
  long outputs = 0;
  for (int k = 0; k < int(d.emg_rate_hz()); ++k) {
    const double t = k / d.emg_rate_hz();
    d.push_emg(t, emg);
    if (k % 5 == 0) {
      d.push_hand_imu(t, Eigen::Vector3d(0, 0, 9.80665), Eigen::Vector3d::Zero(), &level);
      d.push_forearm_imu(t, level);
    }
    while (d.poll(out)) ++outputs;
  }
  std::cout << "decoded " << outputs << " windows\n";
  return outputs > 0 ? 0 : 1;
}
