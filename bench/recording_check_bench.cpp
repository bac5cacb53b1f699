// What the child-process check of an untrusted recording costs next to
// reading it: one minute of 64-channel sEMG at 2 kHz with both IMUs
// (docs/recording-format.md, "Damaged files").
#include <benchmark/benchmark.h>

#include <filesystem>

#include "midhmi/io/recording_check.hpp"
#include "midhmi/io/recording_file.hpp"

namespace {

using namespace midhmi;

const std::filesystem::path& minute_file() {
  static const std::filesystem::path p = [] {
    const auto path = std::filesystem::temp_directory_path() / "midhmi_bench_check_minute.h5";
    io::Recording r;
    const int n = 120000, m = 24000;
    io::EmgStream e;
    for (int i = 0; i < n; ++i) e.t.push_back(i / 2000.0);
    e.data = io::Rows<float>::Random(n, 64) * 100.0f;
    r.emg = e;
    for (auto* imu : {&r.hand_imu, &r.forearm_imu}) {
      io::ImuStream s;
      for (int i = 0; i < m; ++i) s.t.push_back(i / 400.0);
      s.acc = io::Rows<double>::Random(m, 3);
      s.gyro = io::Rows<double>::Random(m, 3);
      s.quat = io::Rows<double>::Zero(m, 4);
      s.quat.col(0).setOnes();
      *imu = s;
    }
    std::filesystem::remove(path);
    io::write_recording(path, r);
    return path;
  }();
  return p;
}

void BM_ReadRecording(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(io::read_recording(minute_file()));
  state.counters["MB"] = double(std::filesystem::file_size(minute_file())) / 1e6;
}
BENCHMARK(BM_ReadRecording)->Unit(benchmark::kMillisecond);

void BM_CheckRecordingInChild(benchmark::State& state) {
  for (auto _ : state) io::check_recording_in_child(minute_file());
  state.counters["MB"] = double(std::filesystem::file_size(minute_file())) / 1e6;
}
BENCHMARK(BM_CheckRecordingInChild)->Unit(benchmark::kMillisecond);

}  // namespace
