// The multi-subject evaluation on a small plan: every person is decoded
// every way, the summaries are the mean and sample sd of the sessions'
// own metrics, and a stored evaluation reads back to the same tables.
#include <gtest/gtest.h>

#include <cmath>

#include "midhmi/core/error.hpp"
#include "midhmi/eval/online_evaluation.hpp"
#include "midhmi/models/default_model.hpp"
#include "thrown_message.hpp"

namespace midhmi::eval {
namespace {

OnlineEvaluation small_evaluation() {
  OnlineEvaluationOptions o;
  o.simulation.plan.grasp_s = 2.0;
  o.simulation.plan.rest_s = 1.0;
  o.simulation.plan.repetitions = 1;
  o.people = 2;
  o.seeds = {4242};
  DecoderOptions latch, smoothed;
  latch.force.policy = decoder::ForcePolicy::latch;
  smoothed.force.policy = decoder::ForcePolicy::smoothed;
  o.variants = {{"latch", latch}, {"smoothed", smoothed}};
  return evaluate_online(models::default_model_for(64), o);
}

const OnlineEvaluation& evaluation() {
  static const OnlineEvaluation e = small_evaluation();
  return e;
}

TEST(OnlineEvaluation, SummariesAreTheSessionsMeanAndSampleSd) {
  const OnlineEvaluation& e = evaluation();
  ASSERT_EQ(e.sessions.size(), 4u);  // 2 people x 2 variants
  ASSERT_EQ(e.summaries.size(), 2u);
  EXPECT_EQ(e.summaries[0].variant, "latch");
  EXPECT_EQ(e.description, "2 unseen simulated people (S11-S12, seeds 4242; 1 x 2 s grasps)");
  for (const auto& s : e.summaries) {
    std::vector<double> ca;
    long successes = 0, attempts = 0;
    for (const auto& sc : e.sessions)
      if (sc.variant == s.variant) {
        ca.push_back(sc.metrics.ca_debounced);
        for (const auto& [g, out] : sc.metrics.grasp_success) {
          successes += out.successes;
          attempts += out.attempts;
        }
      }
    ASSERT_EQ(ca.size(), 2u);
    const Spread& got = s.figures.at("CA");
    EXPECT_EQ(got.n, 2);
    EXPECT_DOUBLE_EQ(got.mean, (ca[0] + ca[1]) / 2);
    EXPECT_NEAR(got.sd, std::abs(ca[0] - ca[1]) / std::sqrt(2.0), 1e-12);  // sample sd of two values
    long s_sum = 0, a_sum = 0;
    for (const auto& [g, x] : s.grasp_success) {
      s_sum += x.first;
      a_sum += x.second;
    }
    EXPECT_EQ(s_sum, successes);
    EXPECT_EQ(a_sum, attempts);
    EXPECT_EQ(a_sum, 2 * 7) << "each of the seven grasps once per person";
  }
  // The force policy changes the command only: the gestures are the same.
  EXPECT_EQ(e.summaries[0].figures.at("CA").mean, e.summaries[1].figures.at("CA").mean);
  EXPECT_EQ(e.summaries[0].figures.at("estimate_R2").mean, e.summaries[1].figures.at("estimate_R2").mean);
  EXPECT_NE(e.summaries[0].figures.at("grip_R2").mean, e.summaries[1].figures.at("grip_R2").mean);
}

TEST(OnlineEvaluation, AStoredEvaluationReadsBackToTheSameTables) {
  const OnlineEvaluation& e = evaluation();
  const auto back = OnlineEvaluation::summaries_from_json(nlohmann::json::parse(e.to_json().dump()), "e.json");
  EXPECT_EQ(back.description, e.description);
  EXPECT_EQ(back.markdown(), e.markdown());
  EXPECT_NE(e.markdown().find("| figure | latch | smoothed |"), std::string::npos) << e.markdown();
  std::string message = test::thrown_message([&] {
    OnlineEvaluation::summaries_from_json(
        nlohmann::json{{"classes", {"Re"}}, {"variants", {{{"figures", 1}}}}},
        "bad.json");
  });
  EXPECT_NE(message.find("bad.json: not an eval-online summary"),
            std::string::npos)
      << message;
}

}  // namespace
}  // namespace midhmi::eval
