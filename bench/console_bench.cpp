// What the operator's console costs the decode path: the decoder bench's
// session (the shipped 64-channel default, a simulated person it never
// saw) decoded sample by sample, each output handed to the commands' JSON
// formatter as serve does, without a console, with one (ConsoleSink: the
// line and the window's sEMG RMS published), and with one that a client
// reads as an event stream meanwhile. Each window step is timed on its own:
// p50 and p99 per step, and the mean.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>

#include "midhmi/core/statistics.hpp"
#include "midhmi/decoder.hpp"
#include "midhmi/models/default_model.hpp"
#include "midhmi/online/command_json.hpp"
#include "midhmi/online/console.hpp"
#include "midhmi/online/recording_player.hpp"
#include "midhmi/sim/session_simulator.hpp"
// After Eigen: <resolv.h>, which httplib.h includes, defines _res, a name Eigen uses.
#include <httplib.h>

namespace {

using namespace midhmi;

const io::Recording& session() {
  static const io::Recording r = [] {
    sim::SimulationOptions o;
    o.seed = 909;  // the decoder bench's session
    o.plan.grasp_s = 3.0;
    o.plan.rest_s = 1.0;
    return sim::simulate_session(o, sim::study_subject(o.seed, 9), 1);
  }();
  return r;
}

enum class Mode { none, console, console_streaming };

void BM_DecodeStepWithConsole(benchmark::State& state, Mode mode) {
  const io::Recording& r = session();
  Decoder d = Decoder::from_file(models::default_model_for(r.emg->channels()));
  std::unique_ptr<online::Console> console;
  std::unique_ptr<online::ConsoleSink> sink;
  if (mode != Mode::none) {
    online::ConsoleSetup s;
    s.classes = d.class_names();
    s.emg_channels = d.emg_channels();
    online::ConsoleOptions o;
    o.bind = "127.0.0.1:0";
    console = std::make_unique<online::Console>(s, o);
    sink = std::make_unique<online::ConsoleSink>(*console, d);
  }
  // A browser's share of the work: reading the stream as it comes.
  std::atomic<bool> stop{false};
  std::atomic<long> bytes{0};
  std::thread reader;
  if (mode == Mode::console_streaming) {
    reader = std::thread([&] {
      httplib::Client c("127.0.0.1", console->port());
      c.Get("/events", [&](const char*, std::size_t n) {
        bytes += long(n);
        return !stop.load();
      });
    });
    while (console->counters().streams_open == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::string line;
  const std::vector<std::string>& classes = d.class_names();
  std::vector<double> steps;
  steps.reserve(1 << 16);
  auto last = std::chrono::steady_clock::now();
  const auto on_output = [&](const DecoderOutput& o) {
    online::format_command(line, o, classes, {});  // what serve does with every output
    if (sink) sink->send(o, classes, {});
    const auto now = std::chrono::steady_clock::now();
    if (steps.size() < steps.capacity()) steps.push_back(std::chrono::duration<double, std::micro>(now - last).count());
    last = now;
  };
  online::play_recording(d, r, on_output, "simulated session");  // warm-up: every buffer sized
  steps.clear();
  long outputs = 0;
  for (auto _ : state) {
    d.reset();
    last = std::chrono::steady_clock::now();
    outputs += online::play_recording(d, r, on_output, "simulated session");
  }
  stop = true;
  if (console) console.reset();  // closes the stream, so the reader returns
  if (reader.joinable()) reader.join();
  state.counters["window"] = benchmark::Counter(double(outputs), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["p50_us"] = percentile(steps, 0.5);
  state.counters["p99_us"] = percentile(steps, 0.99);
  state.counters["stream_kB"] = double(bytes.load()) / 1000.0;
}

// The console's own share of a window step, alone: ConsoleSink::send of one
// real output (format the line, publish it, the window's RMS, publish it),
// beside the formatting serve does for the commands link anyway.
struct OneOutput {
  Decoder d = Decoder::from_file(models::default_model_for(64));
  DecoderOutput out;
  OneOutput() {
    online::play_recording(d, session(), [&](const DecoderOutput& o) { if (o.gesture_valid) out = o; }, "simulated session");
  }
};

void BM_ConsoleSinkSend(benchmark::State& state) {
  static OneOutput one;
  online::ConsoleSetup s;
  s.classes = one.d.class_names();
  s.emg_channels = one.d.emg_channels();
  online::ConsoleOptions o;
  o.bind = "127.0.0.1:0";
  online::Console console(s, o);
  online::ConsoleSink sink(console, one.d);
  for (auto _ : state) sink.send(one.out, one.d.class_names(), {});
}

void BM_CommandLineFormat(benchmark::State& state) {
  static OneOutput one;
  std::string line;
  for (auto _ : state) {
    online::format_command(line, one.out, one.d.class_names(), {});
    benchmark::DoNotOptimize(line.data());
  }
}

BENCHMARK(BM_ConsoleSinkSend)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CommandLineFormat)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_DecodeStepWithConsole, no_console, Mode::none)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK_CAPTURE(BM_DecodeStepWithConsole, console, Mode::console)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK_CAPTURE(BM_DecodeStepWithConsole, console_streaming, Mode::console_streaming)->Unit(benchmark::kMillisecond)->MinTime(3.0);

}  // namespace
