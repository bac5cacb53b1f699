// The streaming alignment's filters start in the steady state of the first
// sEMG sample, live (the Decoder) and offline (align_session) alike: an
// electrode's DC offset passes with the band-pass's DC gain (0) from the
// first sample instead of ringing at the offset's amplitude, again after
// reset(); a filter started at rest, as before, rings.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "midhmi/signal/session_aligner.hpp"

namespace midhmi::signal {
namespace {

// The sEMG outputs of `samples` constant pushes of x0 (no IMUs needed).
std::vector<float> filtered_constant(SessionAligner& a, float x0, int samples) {
  std::vector<float> out;
  const std::vector<float> x = {x0, 0.5f * x0};
  const auto keep = [&](long i) { out.push_back(a.sample(i).emg[0]); };
  for (int k = 0; k < samples; ++k) {
    a.push_emg(k / a.config().rate_hz, x, keep);
    a.advance(std::numeric_limits<double>::infinity(), keep);
  }
  return out;
}

TEST(SessionAligner, AnElectrodeOffsetDoesNotRingThroughTheBandPass) {
  SessionAlignerConfig c;
  c.channels = 2;
  c.rate_hz = 1000;
  c.preprocessing = Preprocessing::standard(1000, 50);
  c.need_wrist = false;
  SessionAligner a(c);
  const float offset = -55000.0f;  // -55 mV in uV
  for (int session = 0; session < 2; ++session) {
    const std::vector<float> y = filtered_constant(a, offset, 2000);
    ASSERT_EQ(y.size(), 2000u);
    for (std::size_t k = 0; k < y.size(); ++k) ASSERT_LT(std::abs(y[k]), 1e-6f * std::abs(offset)) << "session " << session << ", sample " << k;
    a.reset();
  }
  // Started at rest, the same input rings at the offset's amplitude.
  SosFilter<double> rest = c.preprocessing.make_filter(1);
  double peak = 0;
  for (int k = 0; k < 2000; ++k) {
    Eigen::VectorXd x(1);
    x[0] = offset;
    rest.process(x);
    peak = std::max(peak, std::abs(x[0]));
  }
  EXPECT_GT(peak, 0.1 * std::abs(offset));
}

}  // namespace
}  // namespace midhmi::signal
