// midhmi eval-force end to end on a synthetic grip-force recording (the CSV
// the data set has: t, emg0..emg7 at 200 Hz, force_n): the with-rest
// protocol tests every squeeze with the rest around it, the JSON says so,
// and ridge on log amplitude follows a force that sets the sEMG amplitude.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "midhmi_test.hpp"

namespace midhmi {
namespace {

// 30 s, three squeezes (4, 8 and 12 N) of 4 s: each channel's sEMG is noise
// whose amplitude grows with the force, as a muscle's does.
void write_recording(const std::filesystem::path& path) {
  std::ofstream f(path);
  f << "t,emg0,emg1,emg2,emg3,emg4,emg5,emg6,emg7,force_n\n";
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n(0, 1);
  const double starts[] = {4, 13, 22}, levels[] = {4, 8, 12};
  for (int k = 0; k < 6000; ++k) {
    const double t = k / 200.0;
    double force = 0;
    for (int i = 0; i < 3; ++i)
      if (t >= starts[i] && t < starts[i] + 4) force = levels[i] * std::min(1.0, (t - starts[i]) / 0.5);
    f << t;
    for (int c = 0; c < 8; ++c) f << "," << std::lround((2 + 3 * force * (1 + 0.1 * c)) * n(rng)) % 128;
    f << "," << force << "\n";
  }
}

TEST(EvalForceCli, WithRestTestsEverySqueezeWithTheRestAroundIt) {
  test::TempDir dir("eval_force");
  std::filesystem::create_directories(dir / "data");
  write_recording(dir / "data" / "recording_v1.csv");
  const auto r = test::run_cli("eval-force --data " + (dir / "data").string() + " --json " + (dir / "f.json").string() +
                               " --window 0.26 --step 0.05 --force-epochs 2 --fe-blocks 1 --lstm-hidden 8 --threads 1 --seed 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Protocol with-rest."), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(test::read_file(dir / "f.json"));
  EXPECT_EQ(j.at("protocol"), "with-rest");
  EXPECT_EQ(j.at("folds"), 3);
  ASSERT_TRUE(j.at("median_r2").contains("mcf") && j.at("median_r2").contains("ridge"));
  // The folds cover the recording: about 30 s of windows every 50 ms between them.
  long windows = 0;
  for (const auto& f : j.at("per_fold")) windows += f.at("windows").get<long>();
  EXPECT_GT(windows, 560);
  EXPECT_LE(windows, 600);
  EXPECT_GT(j.at("median_r2").at("ridge").get<double>(), 0.8);  // log amplitude follows the force, rest included

  const auto squeeze = test::run_cli("eval-force --data " + (dir / "data").string() + " --protocol squeeze --json " +
                                     (dir / "s.json").string() + " --window 0.26 --step 0.05 --force-epochs 1 --fe-blocks 1 "
                                     "--lstm-hidden 8 --threads 1");
  ASSERT_EQ(squeeze.exit_code, 0) << squeeze.err;
  const auto s = nlohmann::json::parse(test::read_file(dir / "s.json"));
  EXPECT_EQ(s.at("protocol"), "squeeze");
  long squeeze_windows = 0;
  for (const auto& f : s.at("per_fold")) squeeze_windows += f.at("windows").get<long>();
  EXPECT_LT(squeeze_windows, 260);  // three 4 s squeezes only

  const auto none = test::run_cli("eval-force --data " + (dir / "data").string() + " --protocol across --force-epochs 1");
  EXPECT_NE(none.exit_code, 0);
  EXPECT_NE(none.err.find("no person with two recordings"), std::string::npos) << none.err;
  const auto bad = test::run_cli("eval-force --data " + (dir / "data").string() + " --protocol rest");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("--protocol: unknown force protocol 'rest'"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace midhmi
