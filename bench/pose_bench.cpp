// Cost per IMU sample of the hand pose path: Soft-ZUPT with each detector,
// alone and inside HandPoseEstimator (attitude filter + detector + Soft-ZUPT).
#include <benchmark/benchmark.h>

#include <vector>

#include "midhmi/pose/pose_factory.hpp"
#include "midhmi/sim/imu_model.hpp"
#include "midhmi/sim/kinematics.hpp"

namespace {

using namespace midhmi;
using V = Eigen::Vector3d;

std::vector<ImuSample> samples() {
  sim::ReachHoldTrajectory traj({{V::Zero(), V::Zero(), 0.0, 0.5},
                                 {V(0.3, 0.1, 0.05), V(0, 0, 0.4), 0.8, 0.5},
                                 {V(0.0, 0.2, 0.1), V(0.3, 0, -0.2), 0.8, 0.5}});
  sim::ImuModelParams p;
  p.acc_noise_std = 0.02;
  p.gyro_noise_std = 0.003;
  sim::ImuModel model(p, 1);
  std::vector<ImuSample> out;
  for (int k = 0; k / 400.0 < traj.duration(); ++k) {
    const auto r = model.read(traj.at(k / 400.0));
    ImuSample s;
    s.t = k / 400.0;
    s.acc = r.specific_force;
    s.gyro = r.gyro;
    s.stationary_label = traj.is_holding(s.t);
    out.push_back(s);
  }
  return out;
}

void BM_SoftZuptWithDetector(benchmark::State& state, const char* detector) {
  const auto data = samples();
  DetectorConfig dc;
  dc.kind = parse_detector_kind(detector);
  auto d = make_detector(dc, 400);
  SoftZupt z;
  ImuHistory history(64);
  std::size_t k = 0;
  for (auto _ : state) {
    const ImuSample& s = data[k];
    history.push_back(s);
    const bool stationary = d->is_stationary(history);
    benchmark::DoNotOptimize(z.step(1.0 / 400.0, s.acc - V(0, 0, 9.80665), stationary));
    if (++k == data.size()) k = 0;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["ns/sample"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_SoftZuptWithDetector, shoe, "shoe");
BENCHMARK_CAPTURE(BM_SoftZuptWithDetector, ared, "ared");
BENCHMARK_CAPTURE(BM_SoftZuptWithDetector, mav, "mav");
BENCHMARK_CAPTURE(BM_SoftZuptWithDetector, labels, "labels");

// The whole estimator at 400 Hz, fed the simulated samples over and over
// with the clock running on.
void run_estimator(benchmark::State& state, const PoseConfig& c) {
  const auto data = samples();
  auto est = make_hand_pose_estimator(c, 400);
  std::size_t k = 0;
  double t0 = 0;
  for (auto _ : state) {
    ImuSample s = data[k];
    s.t += t0;
    benchmark::DoNotOptimize(est.update(s));
    if (++k == data.size()) {
      k = 0;
      t0 += data.back().t + 1.0 / 400.0;
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["ns/sample"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_HandPoseEstimator(benchmark::State& state, const char* detector) {
  PoseConfig c;
  c.detector.kind = parse_detector_kind(detector);
  c.options.attitude = AttitudeSource::filter;
  run_estimator(state, c);
}
BENCHMARK_CAPTURE(BM_HandPoseEstimator, filter_shoe_softzupt, "shoe");

}  // namespace

namespace {

void BM_ZuptEkf(benchmark::State& state, const char* detector, bool biases) {
  PoseConfig c;
  c.detector.kind = parse_detector_kind(detector);
  c.estimator.kind = EstimatorKind::ekf;
  c.estimator.ekf.estimate_biases = biases;
  c.options.attitude = AttitudeSource::filter;
  run_estimator(state, c);
}
BENCHMARK_CAPTURE(BM_ZuptEkf, filter_shoe_15_states, "shoe", true);
BENCHMARK_CAPTURE(BM_ZuptEkf, filter_shoe_9_states, "shoe", false);

}  // namespace
