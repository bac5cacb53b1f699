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
    w.valid = true;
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

}  // namespace
}  // namespace midhmi::eval
