// The smallest use of the Decoder: push samples as a device driver would,
// poll one output per window step.
//
//   example_decode_pushed_samples MODEL.safetensors
//
// Samples here are made up (noise sEMG, a still hand); a real program
// pushes what its drivers receive.
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "midhmi/decoder.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s MODEL.safetensors\n", argv[0]);
    return 2;
  }
  try {
    midhmi::Decoder decoder = midhmi::Decoder::from_file(argv[1]);
    const int channels = decoder.emg_channels();
    const double emg_rate = decoder.emg_rate_hz(), imu_rate = 400.0;
    std::mt19937 rng(1);
    std::normal_distribution<float> noise(0.0f, 20.0f);
    std::vector<float> emg(static_cast<std::size_t>(channels));
    const midhmi::Quatd level;  // both IMUs level and aligned
    midhmi::DecoderOutput out;
    int outputs = 0;
    for (int k = 0; k < int(2.0 * emg_rate); ++k) {  // two seconds
      const double t = k / emg_rate;
      for (auto& x : emg) x = noise(rng);
      decoder.push_emg(t, emg);
      if (k % int(emg_rate / imu_rate) == 0) {  // an IMU sample is due
        const double ti = t;
        decoder.push_hand_imu(ti, Eigen::Vector3d(0, 0, 9.80665), Eigen::Vector3d::Zero(), &level);
        decoder.push_forearm_imu(ti, level);
      }
      while (decoder.poll(out)) {
        if (++outputs % 50 == 0)
          std::printf("t %.3f s  %s  gesture %s (p %.2f)  grip %.1f N  robot (%.3f, %.3f, %.3f) m\n", out.t,
                      out.valid ? "valid  " : "invalid", decoder.class_names()[std::size_t(out.gesture)].c_str(),
                      out.probabilities.size() ? out.probabilities[out.gesture] : 0.0f, out.grip_force, out.robot_position.x(),
                      out.robot_position.y(), out.robot_position.z());
      }
    }
    std::printf("%d outputs, %ld rejected samples\n", outputs, decoder.stats().rejected_emg + decoder.stats().rejected_hand);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
