// The pieces of the transfer and force evaluations: the first cycle of a
// session, and the squeezes of a grip-force recording (on the real data
// where ../shared/data holds it).
#include <gtest/gtest.h>

#include "midhmi/core/error.hpp"
#include "midhmi/eval/force_evaluation.hpp"
#include "midhmi/eval/transfer_evaluation.hpp"
#include "midhmi/io/myo_dataset.hpp"
#include "midhmi_test.hpp"

namespace midhmi::eval {
namespace {

TEST(Transfer, TheFirstCycleIsTheFirstRepetitionsAndTheirSamples) {
  io::Recording r;
  r.subject = "S";
  r.session = "training0";
  io::EmgStream e;
  e.rate_hz = 10;
  for (int k = 0; k < 100; ++k) e.t.push_back(0.1 * k);
  e.data = io::Rows<float>::Zero(100, 2);
  r.emg = e;
  io::LabelStream l;
  l.names = {"a", "b"};
  for (int i = 0; i < 5; ++i) {
    l.t_start.push_back(2.0 * i);
    l.t_end.push_back(2.0 * i + 1.5);
    l.gesture.push_back(i % 2);
  }
  r.labels = l;
  const io::Recording c = first_repetitions(r, 3);
  EXPECT_EQ(c.labels->size(), 3u);
  EXPECT_EQ(c.labels->names, l.names);
  EXPECT_DOUBLE_EQ(c.labels->t_end.back(), 5.5);
  EXPECT_EQ(c.emg->size(), 55u);  // samples before 5.5 s
  EXPECT_EQ(c.emg->data.rows(), 55);
  EXPECT_THROW(first_repetitions(r, 6), InputError);
}

// A 20 s recording at 10 Hz with squeezes at 2-4, 8-10 and 14-16 s.
GripRecording three_squeezes(const std::string& name, const std::string& unit = "N") {
  GripRecording g;
  g.name = name;
  g.unit = unit;
  io::EmgStream e;
  e.rate_hz = 10;
  for (int k = 0; k < 200; ++k) e.t.push_back(0.1 * k);
  e.data = io::Rows<float>::Zero(200, 2);
  g.recording.emg = e;
  g.squeezes = {{2, 4}, {8, 10}, {14, 16}};
  return g;
}

TEST(Force, WithRestEachFoldTestsASqueezeAndTheRestAroundItAndTrainsOnTheRest) {
  const std::vector<GripRecording> r = {three_squeezes("recording_v2.csv")};
  const auto folds = plan_force_folds(r, ForceProtocol::with_rest, 0.5);
  ASSERT_EQ(folds.size(), 3u);
  // Midpoints 6 and 12 s; the first and last reach the ends (0 and 20 s, one sample past the last).
  EXPECT_EQ(folds[0].tested, std::make_pair(0.0, 6.0));
  EXPECT_EQ(folds[1].tested, std::make_pair(6.0, 12.0));
  EXPECT_DOUBLE_EQ(folds[2].tested.first, 12.0);
  EXPECT_NEAR(folds[2].tested.second, 20.0, 1e-9);
  // Trained on everything else, half a window away from the tested stretch.
  ASSERT_EQ(folds[1].train.size(), 1u);
  const auto& t = folds[1].train[0].second;
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0], std::make_pair(0.0, 5.5));
  EXPECT_DOUBLE_EQ(t[1].first, 12.5);
  EXPECT_NEAR(t[1].second, 20.0, 1e-9);
  EXPECT_EQ(folds[0].train[0].second[0].second, -0.5);  // nothing before the first fold's stretch
  EXPECT_EQ(folds[2].squeeze, 3);
  EXPECT_EQ(folds[2].seed, 2u);
}

TEST(Force, BySqueezeEachFoldTestsOneSqueezeAndTrainsOnTheOthers) {
  const std::vector<GripRecording> r = {three_squeezes("recording_v2.csv")};
  const auto folds = plan_force_folds(r, ForceProtocol::squeeze, 0.5);
  ASSERT_EQ(folds.size(), 3u);
  EXPECT_EQ(folds[1].tested, std::make_pair(8.0, 10.0));
  EXPECT_EQ(folds[1].train[0].second, (std::vector<std::pair<double, double>>{{2, 4}, {14, 16}}));
}

TEST(Force, AcrossRecordingsPairsThoseOfOnePerson) {
  EXPECT_EQ(person_of("recording_v11_2.csv"), "v11");
  EXPECT_EQ(person_of("recording_v11.csv"), "v11");
  EXPECT_EQ(person_of("recording_v3_2.csv"), "v3");
  EXPECT_EQ(person_of("recording_v10.csv"), "v10");
  const std::vector<GripRecording> r = {three_squeezes("recording_v10.csv"), three_squeezes("recording_v11.csv", "ADC"),
                                        three_squeezes("recording_v11_2.csv", "ADC")};
  const auto folds = plan_force_folds(r, ForceProtocol::across, 0.5);
  ASSERT_EQ(folds.size(), 2u);  // v10 has no partner
  EXPECT_EQ(folds[0].test, &r[1]);
  ASSERT_EQ(folds[0].train.size(), 1u);
  EXPECT_EQ(folds[0].train[0].first, &r[2]);
  EXPECT_EQ(folds[1].test, &r[2]);
  EXPECT_EQ(folds[1].squeeze, 0);
  EXPECT_DOUBLE_EQ(folds[1].tested.first, 0.0);
  const std::vector<GripRecording> mixed = {three_squeezes("recording_v11.csv", "N"), three_squeezes("recording_v11_2.csv", "ADC")};
  EXPECT_THROW(plan_force_folds(mixed, ForceProtocol::across, 0.5), InputError);
  EXPECT_EQ(protocol_from_name("with-rest"), ForceProtocol::with_rest);
  EXPECT_THROW(protocol_from_name("rest"), ConfigError);
}

TEST(Force, TheSummaryIsTheMediansPerRecordingAndOverAll) {
  std::vector<ForceFold> folds = {{"a.csv", "N", 1, 10, 0.9, 1.0, 0.5, 2.0},
                                  {"a.csv", "N", 2, 10, 0.7, 3.0, 0.8, 1.0},
                                  {"b.csv", "ADC", 1, 10, 0.2, 9.0, 0.1, 8.0}};
  const ForceSummary s = summarise_force(ForceProtocol::with_rest, folds);
  ASSERT_EQ(s.recordings.size(), 2u);
  EXPECT_EQ(s.recordings[0].recording, "a.csv");
  EXPECT_EQ(s.recordings[0].folds, 2u);
  EXPECT_DOUBLE_EQ(s.recordings[0].r2_net, 0.8);  // the median of 0.9 and 0.7
  EXPECT_DOUBLE_EQ(s.recordings[0].rmse_ridge, 1.5);
  EXPECT_EQ(s.folds, 3u);
  EXPECT_DOUBLE_EQ(s.r2_net, 0.7);
  EXPECT_DOUBLE_EQ(s.r2_ridge, 0.5);
  EXPECT_EQ(s.net_above_ridge, 2u);
  const auto j = s.to_json();
  EXPECT_EQ(j.at("protocol"), "with-rest");
  EXPECT_EQ(j.at("folds"), 3);
  EXPECT_DOUBLE_EQ(j.at("median_r2").at("mcf").get<double>(), 0.7);
  EXPECT_EQ(j.at("per_fold").size(), 3u);
  EXPECT_NE(s.markdown().find("| **all folds** | 3 | **0.700** | **0.500** |"), std::string::npos) << s.markdown();
  EXPECT_THROW(summarise_force(ForceProtocol::across, {}), InputError);
}

TEST(Force, SqueezesAreTheMergedRunsAboveTheThreshold) {
  io::ForceStream f;
  f.rate_hz = 10;
  // 0..1 s off, 1..4 s on with a 0.5 s dip (merged), a 0.3 s blip at 5.5 s (too short), 7.5..9.5 s on.
  for (int k = 0; k < 100; ++k) {
    const double t = 0.1 * k;
    const bool on = (t >= 1 && t < 4 && !(t >= 2 && t < 2.5)) || (t >= 5.5 && t < 5.75) || (t >= 7.5 && t < 9.45);
    f.t.push_back(t);
    f.value.push_back(on ? 10.0 : 0.2);
  }
  const auto s = squeezes_of(f, {0.1, 1.0, 1.0});
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s[0].first, 1.0, 1e-9);
  EXPECT_NEAR(s[0].second, 4.0, 1e-9);
  EXPECT_NEAR(s[1].first, 7.5, 1e-9);
  EXPECT_NEAR(s[1].second, 9.5, 1e-9);
}

TEST(Force, TheGripForceRecordingsHaveTheirSqueezes) {
  const auto dir = test::shared_data_dir() / "myo-grip-force";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no " << dir << " (the MYO grip-force recordings)";
  const auto recordings = read_grip_force(dir);
  ASSERT_EQ(recordings.size(), 12u);
  EXPECT_EQ(recordings.front().name, "recording_v2.csv");  // natural order
  int newtons = 0;
  for (const auto& g : recordings) {
    EXPECT_GE(g.squeezes.size(), 3u) << g.name;
    EXPECT_EQ(g.recording.emg->channels(), 8);
    newtons += g.unit == "N";
  }
  EXPECT_EQ(newtons, 6);
  for (const auto& g : recordings) {
    if (g.name == "recording_v10.csv") {
      EXPECT_EQ(g.squeezes.size(), 6u);
    }
  }
}

}  // namespace
}  // namespace midhmi::eval
