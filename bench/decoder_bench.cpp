// Cost per window step of the whole decode path, as a robot-side process
// runs it: the shipped 64-channel default model (ADF-Net, the MCF-Nets, the
// stationarity MLP) behind the Decoder, fed a simulated session sample by
// sample (sEMG at 2 kHz, both IMUs at 400 Hz) in session-time order. One
// iteration decodes the whole session after a reset(); `window` is the
// time per window step (37.5 ms of signal), pushes of its samples included.
#include <benchmark/benchmark.h>

#include "midhmi/decoder.hpp"
#include "midhmi/models/default_model.hpp"
#include "midhmi/online/recording_player.hpp"
#include "midhmi/sim/session_simulator.hpp"

namespace {

using namespace midhmi;

const io::Recording& session() {
  static const io::Recording r = [] {
    sim::SimulationOptions o;
    o.seed = 909;  // the demo's seed: people the default model never saw
    o.plan.grasp_s = 3.0;
    o.plan.rest_s = 1.0;
    return sim::simulate_session(o, sim::study_subject(o.seed, 9), 1);
  }();
  return r;
}

void BM_DecoderWindowStep(benchmark::State& state, EstimatorKind estimator) {
  const io::Recording& r = session();
  DecoderOptions options;
  options.pose_estimator = estimator;
  Decoder d = Decoder::from_file(models::default_model_for(r.emg->channels()), options);
  long outputs = 0;
  auto count = [&](const DecoderOutput& o) { benchmark::DoNotOptimize(o.window); };
  online::play_recording(d, r, count, "simulated session");  // warm-up: every buffer sized
  for (auto _ : state) {
    d.reset();
    outputs += online::play_recording(d, r, count, "simulated session");
  }
  state.counters["window"] = benchmark::Counter(double(outputs), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["windows"] = double(outputs) / double(state.iterations());
}

BENCHMARK_CAPTURE(BM_DecoderWindowStep, ekf, EstimatorKind::ekf)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(BM_DecoderWindowStep, soft_zupt, EstimatorKind::soft_zupt)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
