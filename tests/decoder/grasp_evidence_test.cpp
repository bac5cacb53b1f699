// The gesture decision by evidence over a grasp, on constructed logits with known decisions.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "midhmi/core/error.hpp"
#include "midhmi/decoder/gesture_policy.hpp"
#include "midhmi/decoder/grasp_evidence.hpp"
#include "thrown_message.hpp"

namespace midhmi::decoder {
namespace {

// Logits of rest and three grasps.
Eigen::VectorXf logits(float rest, float g1, float g2, float g3) {
  Eigen::VectorXf l(4);
  l << rest, g1, g2, g3;
  return l;
}

TEST(GraspEvidence, AGraspBeginsAndEndsAfterTheChangeCount) {
  GraspEvidence e(4, {.change = 2, .restart = 0});
  const Eigen::VectorXf rest = logits(5, 0, 0, 0), grasp1 = logits(-2, 4, 0, 0);
  // One grasp window among rest is a flicker; two begin the grasp; two of rest end it.
  const std::vector<Eigen::VectorXf> in = {rest, grasp1, rest, grasp1, grasp1, grasp1, rest, grasp1, rest, rest, rest};
  const std::vector<int> want = {0, 0, 0, 0, 1, 1, 1, 1, 1, 0, 0};
  for (std::size_t i = 0; i < in.size(); ++i) EXPECT_EQ(e.update(in[i]), want[i]) << "window " << i;
}

TEST(GraspEvidence, WhetherTheHandGraspsIsTheGraspsTogetherAgainstRest) {
  // Rest 0.4, each grasp 0.2: the arg-max is rest, but the grasps together
  // (0.6) are more likely; grasp 2 leads them by a little.
  GraspEvidence e(4, {.change = 1});
  EXPECT_EQ(e.update(logits(std::log(0.4f), std::log(0.19f), std::log(0.22f), std::log(0.19f))), 2);
  EXPECT_EQ(e.update(logits(std::log(0.6f), std::log(0.14f), std::log(0.13f), std::log(0.13f))), 0);
}

TEST(GraspEvidence, AHeldGraspOutlastsWindowsLeaningToAnother) {
  GraspEvidence e(4, {.change = 1, .restart = 0, .margin = 0});
  // Five windows for grasp 1 with a margin of 4: evidence 20 over grasp 2.
  for (int i = 0; i < 5; ++i) EXPECT_EQ(e.update(logits(-9, 4, 0, 0)), 1);
  // Windows leaning to grasp 2 by 2 each: the sums tie after 10 (a tie keeps the
  // lower index, grasp 1) and grasp 2 leads after 11.
  for (int k = 1; k <= 10; ++k) EXPECT_EQ(e.update(logits(-9, 0, 2, 0)), 1) << "leaning window " << k;
  EXPECT_EQ(e.update(logits(-9, 0, 2, 0)), 2);
}

TEST(GraspEvidence, TheFirstWindowsOfAGraspAreCorrectedAsTheEvidenceGrows) {
  GraspEvidence e(4, {.change = 1, .margin = 0});
  EXPECT_EQ(e.update(logits(-9, 0, 1, 0)), 2);  // a rising grasp leans to its neighbour
  EXPECT_EQ(e.update(logits(-9, 3, 0, 0)), 1);  // 3 against 1
  EXPECT_EQ(e.update(logits(-9, 3, 0, 0)), 1);
}

TEST(GraspEvidence, TheHeldGraspGivesWayOnlyWhenAnotherLeadsByTheMargin) {
  const std::vector<Eigen::VectorXf> in = {logits(-9, 2, 0, 0), logits(-9, 0, 6, 0), logits(-9, 0, 1, 0), logits(-9, 3, 0, 0)};
  // Without a margin one window leaning to grasp 2 turns the young hold to it.
  GraspEvidence no_margin(4, {.change = 1, .restart = 0, .margin = 0});
  EXPECT_EQ(no_margin.update(in[0]), 1);
  EXPECT_EQ(no_margin.update(in[1]), 2);  // 6 against 2
  // With a margin of 4 nats: 6 against 2 is a lead of exactly 4, not more;
  // 7 against 2 is; then grasp 2 is held and 5 against 7 does not turn it back.
  GraspEvidence e(4, {.change = 1, .restart = 0, .margin = 4});
  const std::vector<int> want = {1, 1, 2, 2};
  for (std::size_t i = 0; i < in.size(); ++i) EXPECT_EQ(e.update(in[i]), want[i]) << "window " << i;
  // The onset names its own window's grasp, whatever the margin.
  GraspEvidence large(4, {.change = 1, .restart = 0, .margin = 100});
  EXPECT_EQ(large.update(logits(-9, 0, 0, 1)), 3);
  EXPECT_EQ(large.update(logits(-9, 50, 0, 0)), 3);
  EXPECT_EQ(large.update(logits(9, 0, 0, 0)), 0);
  EXPECT_EQ(large.update(logits(-9, 1, 0, 0)), 1) << "a new grasp is named afresh";
}

TEST(GraspEvidence, ANegativeOrNanMarginIsNone) {
  for (const double margin : {-3.0, std::nan("")}) {
    GraspEvidence e(4, {.change = 1, .restart = 0, .margin = margin});
    EXPECT_EQ(e.update(logits(-9, 1, 0, 0)), 1);
    EXPECT_EQ(e.update(logits(-9, 0, 2, 0)), 2) << "margin " << margin;
  }
}

TEST(GraspEvidence, ARunOfLeaningWindowsRestartsTheEvidence) {
  GraspEvidence e(4, {.change = 1, .restart = 3});
  for (int i = 0; i < 50; ++i) e.update(logits(-9, 4, 0, 0));  // evidence 200 for grasp 1
  // Two windows leaning to grasp 3, one for grasp 1: the run breaks.
  EXPECT_EQ(e.update(logits(-9, 0, 0, 2)), 1);
  EXPECT_EQ(e.update(logits(-9, 0, 0, 2)), 1);
  EXPECT_EQ(e.update(logits(-9, 4, 0, 0)), 1);
  // Three in a row: the grasp is decided from those three alone.
  EXPECT_EQ(e.update(logits(-9, 0, 0, 2)), 1);
  EXPECT_EQ(e.update(logits(-9, 0, 0, 2)), 1);
  EXPECT_EQ(e.update(logits(-9, 0, 0, 2)), 3);
  EXPECT_EQ(e.update(logits(-9, 1, 0, 0)), 3) << "the evidence before the run is forgotten";
}

TEST(GraspEvidence, EveryGraspStartsFromNoEvidence) {
  GraspEvidence e(4, {.change = 1, .restart = 0});
  for (int i = 0; i < 50; ++i) e.update(logits(-9, 4, 0, 0));
  EXPECT_EQ(e.update(logits(9, 0, 0, 0)), 0);
  EXPECT_EQ(e.update(logits(-9, 0, 1, 0)), 2) << "the previous hold's evidence is forgotten at rest";
  for (int i = 0; i < 50; ++i) e.update(logits(-9, 4, 0, 0));
  e.reset();
  EXPECT_EQ(e.current(), 0);
  EXPECT_EQ(e.update(logits(-9, 0, 0, 1)), 3) << "and at reset";
}

TEST(GraspEvidence, AGapEndsTheHoldsEvidenceButNotTheGrasp) {
  GraspEvidence e(4, {.change = 2, .restart = 0, .margin = 4});
  for (int i = 0; i < 50; ++i) e.update(logits(-9, 4, 0, 0));  // evidence 200 for grasp 1
  EXPECT_EQ(e.current(), 1);
  e.interrupt();
  EXPECT_EQ(e.current(), 1) << "the decision stays through the gap";
  EXPECT_EQ(e.update(logits(-9, 0, 0, 1)), 3) << "the first window after it names the grasp";
  EXPECT_EQ(e.update(logits(-9, 3, 0, 0)), 3) << "3 against 1 is within the margin again";
  // One window of rest after a gap is not a release: the change count still holds.
  e.interrupt();
  EXPECT_EQ(e.update(logits(9, 0, 0, 0)), 3);
  EXPECT_EQ(e.update(logits(9, 0, 0, 0)), 0);
  // At rest a gap changes nothing.
  e.interrupt();
  EXPECT_EQ(e.update(logits(-9, 0, 1, 0)), 0);
  EXPECT_EQ(e.update(logits(-9, 0, 1, 0)), 2);
}

TEST(GraspEvidence, AModelWithoutGraspsOrLogitsOfAnotherSizeStayAtRest) {
  GraspEvidence only_rest(1);
  Eigen::VectorXf one(1);
  one << 3;
  EXPECT_EQ(only_rest.update(one), 0);
  GraspEvidence e(4, {.change = 1});
  EXPECT_EQ(e.update(Eigen::VectorXf::Ones(3)), 0);
}

TEST(GesturePolicy, NamesRoundTripAndAnUnknownNameIsRefused) {
  for (GesturePolicy p : {GesturePolicy::debounce, GesturePolicy::evidence}) EXPECT_EQ(parse_gesture_policy(to_string(p)), p);
  const std::string message = test::thrown_message<ConfigError>([] { parse_gesture_policy("vote"); }, "no error");
  EXPECT_NE(message.find("'vote'"), std::string::npos) << message;
}

}  // namespace
}  // namespace midhmi::decoder
