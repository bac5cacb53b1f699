// Adapting a model to a new user without labels (train::adapt_statistics,
// `midhmi adapt`): the shipped 64-channel default re-estimated on one
// simulated session of a person it never saw (every grasp twice for 8 s
// after 3 s of rest: the session `midhmi eval-online --adapt-statistics`
// adapts on, about 2.5 minutes), 1 and 2 threads. Items are windows.
#include <benchmark/benchmark.h>

#include "midhmi/models/default_model.hpp"
#include "midhmi/sim/session_simulator.hpp"
#include "midhmi/train/statistics_adaptation.hpp"

namespace {

using namespace midhmi;

void BM_AdaptStatisticsDefaultOneSession(benchmark::State& state) {
  static const train::ParentModel parent = train::ParentModel::read(models::default_model_for(64));
  static const train::RecordingSet session = [] {
    sim::SimulationOptions o;
    o.seed = 4242;
    o.plan.repetitions = 2;
    o.plan.grasp_s = 8;
    o.plan.rest_s = 3;
    train::RecordingSet s;
    s.recordings.push_back(sim::simulate_session(o, sim::study_subject(o.seed, 11), 2));
    s.sources.push_back("S11_session2");
    return s;
  }();
  train::StatisticsAdaptationOptions o;
  o.threads = int(state.range(0));
  long windows = 0;
  for (auto _ : state) {
    const train::StatisticsAdaptation a = train::adapt_statistics(parent, session, o);
    windows += a.windows;
    benchmark::DoNotOptimize(a.windows);
  }
  state.SetItemsProcessed(windows);
}
BENCHMARK(BM_AdaptStatisticsDefaultOneSession)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
