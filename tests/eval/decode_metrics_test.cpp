// Decode metrics on a hand-made decoding with known answers: CA before and
// after the debounce, transition delays, and the paper's online grasp
// success (caught within the onset time, held to the release).
#include "midhmi/eval/decode_metrics.hpp"

#include <gtest/gtest.h>

namespace midhmi::eval {
namespace {

const std::vector<std::string> kClasses = {"Re", "CG", "SG"};

io::Recording labelled() {
  io::Recording r;
  io::LabelStream l;
  l.names = kClasses;
  l.t_start = {0, 2, 5, 7, 10, 12};
  l.t_end = {2, 5, 7, 10, 12, 15};
  l.gesture = {0, 1, 0, 2, 0, 1};
  r.labels = l;
  return r;
}

// Windows every 0.1 s ending at t = 0.1 .. 15.0 (length 0.1: centre t - 0.05),
// the debounced gesture given by `deb`, the arg-max always the label.
std::vector<DecodedWindow> decoded(const io::Recording& r, int (*deb)(double)) {
  std::vector<DecodedWindow> out;
  for (int k = 1; k <= 150; ++k) {
    DecodedWindow w;
    w.t = k * 0.1;
    w.window = k - 1;
    w.valid = w.gesture_valid = true;
    w.predicted = r.labels->at(w.t - 0.05);
    w.gesture = deb(w.t);
    out.push_back(w);
  }
  return out;
}

TEST(DecodeMetrics, GraspSuccessNeedsACatchWithinTheOnsetTimeAndAHoldToRelease) {
  const io::Recording r = labelled();
  // CG at 2-5: caught at 2.3 s, held -> success.
  // SG at 7-10: caught only at 8.5 s (1.5 s late) -> failure.
  // CG at 12-15: caught at 12.2 s, lost at 13.0-13.4 -> failure.
  const auto d = decoded(r, [](double t) {
    if (t >= 2.3 && t < 5.2) return 1;
    if (t >= 8.5 && t < 10.2) return 2;
    if (t >= 12.2 && !(t > 12.95 && t < 13.45)) return 1;
    return 0;
  });
  const DecodeMetrics m = decode_metrics(r, d, kClasses, 0.1, 1.0);
  ASSERT_EQ(m.grasp_success.size(), 2u);
  EXPECT_EQ(m.grasp_success.at("CG").attempts, 2);
  EXPECT_EQ(m.grasp_success.at("CG").successes, 1);
  EXPECT_EQ(m.grasp_success.at("SG").attempts, 1);
  EXPECT_EQ(m.grasp_success.at("SG").successes, 0);
  EXPECT_FALSE(m.grasp_success.count("Re"));
  // With a 2 s onset time the late SG counts.
  EXPECT_EQ(decode_metrics(r, d, kClasses, 0.1, 2.0).grasp_success.at("SG").successes, 1);

  EXPECT_EQ(m.labelled_windows, 150);
  EXPECT_DOUBLE_EQ(m.ca_raw, 1.0);
  // Wrong debounced windows: CG 2.1-2.2 and 5.1 (centres 2.05, 2.15 in CG; 5.15 in Re -> 1 wrong),
  // counted by the confusion matrix, whose diagonal gives the same CA.
  long right = 0, total = 0;
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) {
      total += m.confusion[i][j];
      if (i == j) right += m.confusion[i][j];
    }
  EXPECT_EQ(total, 150);
  EXPECT_DOUBLE_EQ(m.ca_debounced, double(right) / 150.0);
  EXPECT_LT(m.ca_debounced, 1.0);
  // Delays from each onset to the first window of it: CG 0.3, Re 0.2, SG 1.5, Re 0.2, CG 0.2 s.
  EXPECT_EQ(m.transitions, 5);
  EXPECT_NEAR(m.median_delay_s, 0.2, 1e-9);
  EXPECT_NEAR(m.mean_delay_s, 2.4 / 5, 1e-9);
  const auto j = m.to_json();
  EXPECT_EQ(j.at("grasp_success").at("CG").at("successes"), 1);
  EXPECT_EQ(j.at("grasp_onset_s"), 1.0);
}

// The grip command and the position target scored against known truths:
// a force sensor reading 10 N during the CG grasp (2-5 s), an estimate that
// is exact, and a command held at 8 N (a latch that held too early); the
// hand moving at 0.1 m/s along x with motion capture, the target lagging
// it by a constant 1 cm, and a grip that steps every window while held.
TEST(DecodeMetrics, TheGripCommandAndThePositionTargetAreScoredAsTheRobotGetsThem) {
  io::Recording r = labelled();
  io::ForceStream f;
  f.rate_hz = 100;
  for (int k = 0; k <= 1500; ++k) {
    f.t.push_back(k * 0.01);
    const double t = k * 0.01;
    f.value.push_back(t >= 2 && t < 5 ? 10.0 + (t - 2) : 0.0);  // 10 N rising by 1 N/s, 0 elsewhere
  }
  r.force = f;
  io::MocapStream mc;
  mc.rate_hz = 100;
  mc.position.resize(1501, 3);
  mc.quat.resize(1501, 4);
  for (int k = 0; k <= 1500; ++k) {
    mc.t.push_back(k * 0.01);
    mc.position.row(k) << 0.1 * k * 0.01, 0, 0;
    mc.quat.row(k) << 1, 0, 0, 0;
  }
  r.mocap = mc;
  auto d = decoded(r, [](double t) { return t - 0.05 >= 2 && t - 0.05 < 5 ? 1 : 0; });
  for (auto& w : d) {
    const double centre = w.t - 0.05;
    const bool grasp = centre >= 2 && centre < 5;
    w.force_estimate = grasp ? 10.0 + (centre - 2) : 0.0;
    w.grip_force = grasp ? 8.0 + (w.window % 2) * 0.5 : 0.0;  // 8 and 8.5 N alternating: a step every window
    w.pose_valid = true;
    w.position = Eigen::Vector3d(0.1 * w.t, 0, 0);
    w.target = Eigen::Vector3d(0.1 * w.t - 0.01, 0, 0);
  }
  const DecodeMetrics m = decode_metrics(r, d, kClasses, 0.1, 1.0);
  ASSERT_EQ(m.force.count("CG"), 1u);
  EXPECT_NEAR(m.force.at("CG").r2, 1.0, 1e-9);
  EXPECT_NEAR(m.force.at("CG").rmse, 0.0, 1e-9);
  // The command against the same 30 windows: errors 10 + (c - 2) - 8 or - 8.5.
  const ForceFit& g = m.grip.at("CG");
  EXPECT_EQ(g.windows, 30);
  double sq = 0;
  for (int k = 0; k < 30; ++k) {
    const double truth = 10.0 + (0.05 + 0.1 * k), cmd = 8.0 + ((20 + k) % 2) * 0.5;  // window index 20 + k
    sq += (truth - cmd) * (truth - cmd);
  }
  EXPECT_NEAR(g.rmse, std::sqrt(sq / 30), 1e-9);
  EXPECT_LT(g.r2, 0.0) << "a command held low explains less than the mean does";
  EXPECT_EQ(m.grip_all.windows, 30);
  // Over the whole session the command is right at rest (0 N): 150 windows.
  EXPECT_EQ(m.grip_session.windows, 150);
  EXPECT_GT(m.grip_session.r2, 0.8);
  // Held from 3 s (onset + 1 s) to 4.8 s (release - 0.2 s): the windows
  // ending at 3.0 .. 4.8 (18 or 17 steps of 0.1 s, as the last window's
  // time rounds), every one of them a change.
  EXPECT_NEAR(m.held_s, 1.75, 0.051);
  EXPECT_NEAR(m.grip_changes_per_s, 10.0, 1e-9);
  // Third differences of an alternation a, b, a, b: 4 (b - a) - ... = 2 N per (0.1 s)^3.
  EXPECT_NEAR(m.grip_jerk_rms, 2.0 / 1e-3, 1e-6);
  EXPECT_NEAR(m.target_jerk_rms, 0.0, 1e-6);  // a constant velocity has no jerk
  // Both move as motion capture does: displacement errors 0, the target's constant offset cancels.
  EXPECT_NEAR(m.position_rmse_m, 0.0, 1e-9);
  EXPECT_NEAR(m.target_rmse_m, 0.0, 1e-9);
  const auto j = m.to_json();
  EXPECT_EQ(j.at("grip_command").at("CG").at("windows"), 30);
  EXPECT_DOUBLE_EQ(j.at("CA").get<double>(), m.ca_debounced);
  EXPECT_DOUBLE_EQ(j.at("ca_debounced").get<double>(), m.ca_debounced) << "the 0.1 name is kept as an alias";
  EXPECT_DOUBLE_EQ(j.at("force_estimate").at("CG").at("R2").get<double>(), m.force.at("CG").r2);
}

// A session without a hand pose is scored on what it has.
TEST(DecodeMetrics, WindowsWithoutAPoseStillScoreTheGesture) {
  const io::Recording r = labelled();
  auto d = decoded(r, [](double t) { return t - 0.05 >= 2 && t - 0.05 < 5 ? 1 : 0; });
  for (auto& w : d) {
    w.valid = false;  // no pose: the command as a whole is not valid
    w.has_pose = w.pose_valid = false;
  }
  const DecodeMetrics m = decode_metrics(r, d, kClasses, 0.1, 1.0);
  EXPECT_EQ(m.labelled_windows, 150);
  EXPECT_EQ(m.valid_windows, 0);
  EXPECT_GT(m.ca_debounced, 0.5);
  EXPECT_EQ(m.pose_samples, 0);
}

}  // namespace
}  // namespace midhmi::eval
