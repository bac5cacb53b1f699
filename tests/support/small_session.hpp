#pragma once
// A small session for the Decoder's tests: the shape of the fixture
// model_small (8-channel sEMG at 2 kHz, IMUs at 400 Hz turning so that the
// wrist quaternion changes, the hand at rest), and a time-ordered pusher.
#include <cmath>
#include <random>
#include <span>

#include "midhmi/decoder.hpp"
#include "midhmi/geometry/so3.hpp"
#include "midhmi/io/recording.hpp"

namespace midhmi::test {

using V = Eigen::Vector3d;

/// 8-channel sEMG at 2 kHz and both IMUs at 400 Hz, off the sEMG clock by 0.7 ms.
inline io::Recording small_recording(double seconds, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 30);
  io::Recording r;
  io::EmgStream e;
  e.rate_hz = 2000;
  const int ne = int(seconds * 2000);
  e.data.resize(ne, 8);
  for (int k = 0; k < ne; ++k) {
    e.t.push_back(k / 2000.0);
    for (int c = 0; c < 8; ++c) e.data(k, c) = float(n(rng) * (1 + std::sin(k / 700.0 + c)));
  }
  r.emg = e;
  const int ni = int(seconds * 400);
  for (auto* s : {&r.hand_imu, &r.forearm_imu}) {
    io::ImuStream imu;
    imu.rate_hz = 400;
    imu.acc.resize(ni, 3);
    imu.gyro.resize(ni, 3);
    imu.quat.resize(ni, 4);
    for (int k = 0; k < ni; ++k) {
      imu.t.push_back(k / 400.0 + 0.0007);  // not on the sEMG clock
      imu.acc.row(k) << 0, 0, 9.80665;
      imu.gyro.row(k) << 0, 0, 0;
    }
    *s = imu;
  }
  for (int k = 0; k < ni; ++k) {
    const double t = r.hand_imu->t[std::size_t(k)];
    const Quatd f = so3::exp(V(0.1 * std::sin(t), 0.2 * t, 0));
    const Quatd h = f * so3::exp(V(0.8 * std::sin(2 * t), 0.3 * std::cos(3 * t), 0.1));
    r.forearm_imu->quat.row(k) << f.w(), f.x(), f.y(), f.z();
    r.hand_imu->quat.row(k) << h.w(), h.x(), h.y(), h.z();
  }
  return r;
}

/// Pushes a recording's samples into a Decoder in time order (on equal
/// times the sEMG, then the hand, then the forearm), as a live run would.
struct Pusher {
  const io::Recording& r;
  std::size_t e = 0, h = 0, f = 0;
  // Pushes the next sample in time order; false when all are in.
  bool next(Decoder& d) {
    const double te = e < r.emg->size() ? r.emg->t[e] : 1e300;
    const double th = h < r.hand_imu->size() ? r.hand_imu->t[h] : 1e300;
    const double tf = f < r.forearm_imu->size() ? r.forearm_imu->t[f] : 1e300;
    if (te == 1e300 && th == 1e300 && tf == 1e300) return false;
    if (te <= th && te <= tf) {
      d.push_emg(te, std::span<const float>(r.emg->data.row(Eigen::Index(e)).data(), 8));
      ++e;
    } else if (th <= tf) {
      const auto& q = r.hand_imu->quat;
      const Quatd quat = Quatd::from_unit_wxyz(q(h, 0), q(h, 1), q(h, 2), q(h, 3));
      d.push_hand_imu(th, r.hand_imu->acc.row(Eigen::Index(h)).transpose(), r.hand_imu->gyro.row(Eigen::Index(h)).transpose(), &quat);
      ++h;
    } else {
      const auto& q = r.forearm_imu->quat;
      d.push_forearm_imu(tf, Quatd::from_unit_wxyz(q(f, 0), q(f, 1), q(f, 2), q(f, 3)));
      ++f;
    }
    return true;
  }
};

}  // namespace midhmi::test
