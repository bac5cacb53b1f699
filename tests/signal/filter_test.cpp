// Filters against their analytic frequency responses, and the causal,
// stateful sample-by-sample filtering against the same responses on sines.
#include <gtest/gtest.h>

#include <cmath>

#include "midhmi/core/error.hpp"
#include "midhmi/signal/filter_design.hpp"
#include "midhmi/signal/preprocessing.hpp"

namespace midhmi::signal {
namespace {

constexpr double kPi = 3.14159265358979323846;
double warp(double f, double fs) { return 2 * fs * std::tan(kPi * f / fs); }

TEST(FilterDesign, ButterworthBandPassMatchesTheAnalyticResponse) {
  // |H|^2 = 1 / (1 + ((W^2 - W1 W2) / ((W2 - W1) W))^(2N)) at the pre-warped W.
  for (const int order : {1, 2, 4, 6}) {
    const double fs = 2000, lo = 20, hi = 450;
    const Sos sos = butterworth_bandpass(order, lo, hi, fs);
    EXPECT_EQ(sos.sections.size(), std::size_t(order));
    const double w1 = warp(lo, fs), w2 = warp(hi, fs);
    for (double f = 1; f < 1000; f *= 1.07) {
      const double w = warp(f, fs);
      const double x = (w * w - w1 * w2) / ((w2 - w1) * w);
      EXPECT_NEAR(sos.gain(f, fs), 1 / std::sqrt(1 + std::pow(x, 2 * order)), 1e-9) << "order " << order << " f " << f;
    }
    EXPECT_NEAR(sos.gain(lo, fs), std::sqrt(0.5), 1e-9);  // -3 dB at the edges
    EXPECT_NEAR(sos.gain(hi, fs), std::sqrt(0.5), 1e-9);
  }
}

TEST(FilterDesign, ButterworthLowAndHighPass) {
  for (const int order : {1, 2, 3, 4}) {
    const double fs = 400, fc = 20;
    const Sos lp = butterworth_lowpass(order, fc, fs), hp = butterworth_highpass(order, fc, fs);
    for (double f = 0.5; f < 199; f *= 1.1) {
      const double r = warp(f, fs) / warp(fc, fs);
      EXPECT_NEAR(lp.gain(f, fs), 1 / std::sqrt(1 + std::pow(r, 2 * order)), 1e-9);
      EXPECT_NEAR(hp.gain(f, fs), 1 / std::sqrt(1 + std::pow(1 / r, 2 * order)), 1e-9);
    }
  }
}

TEST(FilterDesign, NotchRemovesMainsAndKeepsTheRest) {
  const Sos n = notch(50, 30, 2000);
  EXPECT_NEAR(n.gain(50, 2000), 0.0, 1e-12);
  EXPECT_NEAR(n.gain(0, 2000), 1.0, 1e-12);
  EXPECT_NEAR(n.gain(1000, 2000), 1.0, 1e-12);
  // -3 dB bandwidth of f0 / Q (RBJ's definition; edges near f0 -/+ 0.83 Hz).
  EXPECT_NEAR(n.gain(50 + 50.0 / 30 / 2 * 1.0, 2000), std::sqrt(0.5), 0.01);
  EXPECT_GT(n.gain(45, 2000), 0.95);
}

TEST(FilterDesign, RejectsImpossibleSpecifications) {
  EXPECT_THROW(butterworth_bandpass(4, 20, 1200, 2000), ConfigError);  // above Nyquist
  EXPECT_THROW(butterworth_bandpass(4, 450, 20, 2000), ConfigError);
  EXPECT_THROW(butterworth_lowpass(0, 20, 2000), ConfigError);
  EXPECT_THROW(notch(50, 0, 2000), ConfigError);
}

TEST(SosFilter, SampleBySampleFilteringMatchesTheResponseOnSines) {
  const double fs = 2000;
  const Sos sos = butterworth_bandpass(4, 20, 450, fs);
  for (const double f : {5.0, 20.0, 100.0, 450.0, 800.0}) {
    SosFilter<double> filter(sos, 2);
    double peak = 0;
    const int n = 8000;
    for (int k = 0; k < n; ++k) {
      Eigen::Vector2d x(std::sin(2 * kPi * f * k / fs), -std::sin(2 * kPi * f * k / fs));
      filter.process(x);
      if (k > n / 2) {
        peak = std::max(peak, std::abs(x[0]));
        EXPECT_NEAR(x[1], -x[0], 1e-12);  // channels independent and identical
      }
    }
    EXPECT_NEAR(peak, sos.gain(f, fs), 2e-3) << f << " Hz";
  }
}

TEST(SosFilter, StartedInTheSteadyStateAConstantPassesWithTheDcGainFromTheFirstSample) {
  // scipy.signal.sosfilt_zi's property: started with start_steady(x0), a
  // constant input x0 gives the constant output H(1) x0 at every sample.
  const double fs = 1000;
  for (const Sos& sos : {butterworth_bandpass(4, 20, 450, fs), butterworth_highpass(2, 20, fs), butterworth_lowpass(4, 100, fs),
                         notch(50, 30, fs), Preprocessing::standard(fs).sos()}) {
    const double dc = sos.gain(0.0, fs);
    SosFilter<double> filter(sos, 2);
    Eigen::Vector2d x0(-55000.0, 3.5);
    filter.start_steady(x0);
    for (int k = 0; k < 3000; ++k) {
      Eigen::Vector2d x = x0;
      filter.process(x);
      ASSERT_NEAR(x[0], dc * x0[0], 1e-9 * 55000.0) << "sample " << k;
      ASSERT_NEAR(x[1], dc * x0[1], 1e-9 * 55000.0) << "sample " << k;
    }
  }
}

TEST(SosFilter, FromTheSteadyStateASignalOnAnOffsetIsTheOffsetsResponsePlusTheSignals) {
  // Linearity: y(offset + s) from the steady state of the offset equals
  // H(1) offset + y(s) from rest, so only the signal rings, never the offset.
  const double fs = 1000;
  const Sos sos = Preprocessing::standard(fs).sos();
  SosFilter<double> steady(sos, 1), rest(sos, 1), naive(sos, 1);
  const double offset = -60000.0;
  Eigen::Matrix<double, 1, 1> first(offset);
  steady.start_steady(first);
  double worst = 0, naive_peak = 0;
  for (int k = 0; k < 2000; ++k) {
    const double s = k == 0 ? 0.0 : 40.0 * std::sin(0.3 * k) + 10.0 * std::cos(0.07 * k);
    Eigen::Matrix<double, 1, 1> a(offset + s), b(s), c(offset + s);
    steady.process(a);
    rest.process(b);
    naive.process(c);
    worst = std::max(worst, std::abs(a[0] - b[0]));  // the band-pass's DC gain is 0
    naive_peak = std::max(naive_peak, std::abs(c[0]));
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(naive_peak, 10000.0);  // from rest, the offset rings at its own amplitude
}

TEST(Preprocessing, SettlingSamplesAreWhereTheImpulseResponseHasDecayed) {
  EXPECT_EQ(Preprocessing().settling_samples(), 0);
  const Preprocessing p = Preprocessing::standard(1000.0);
  const int n = p.settling_samples(1e-3);
  SosFilter<double> f(p.sos(), 1);
  double peak = 0, after = 0;
  for (int k = 0; k < 20000; ++k) {
    Eigen::Matrix<double, 1, 1> x(k == 0 ? 1.0 : 0.0);
    f.process(x);
    peak = std::max(peak, std::abs(x[0]));
    if (k >= n) after = std::max(after, std::abs(x[0]));
  }
  EXPECT_LE(after, 1e-3 * peak);
  EXPECT_GT(n, 300);    // the 50 Hz notch (Q 30) rings for about half a second ...
  EXPECT_LT(n, 2000);   // ... not for seconds
  EXPECT_LT(p.settling_samples(1e-2), n);
}

TEST(Preprocessing, JsonRoundTripAndTheStandardChain) {
  const auto p = Preprocessing::standard(2000, 50);
  ASSERT_EQ(p.filters().size(), 2u);
  EXPECT_EQ(p.sos().sections.size(), 5u);  // 4 band-pass sections and the notch
  const auto again = Preprocessing::from_json(p.to_json());
  for (double f : {10.0, 50.0, 120.0, 700.0}) EXPECT_DOUBLE_EQ(again.sos().gain(f, 2000), p.sos().gain(f, 2000));
  EXPECT_NEAR(p.sos().gain(50, 2000), 0.0, 1e-9);
  EXPECT_TRUE(Preprocessing::from_json(nlohmann::json::object()).empty());
  // The MYO profile (200 Hz): the band stops below Nyquist.
  const auto myo = Preprocessing::standard(200, 50);
  EXPECT_NEAR(myo.filters()[0].high_hz, 90.0, 1e-12);
}

TEST(Preprocessing, ErrorsNameTheFilterAndField) {
  auto error = [](const char* text) {
    try {
      Preprocessing::from_json(nlohmann::json::parse(text));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(error(R"({"filters": [{"type": "notch"}]})"), "preprocessing: 'rate_hz' is required (filters depend on the sampling rate)");
  EXPECT_EQ(error(R"({"rate_hz": 2000, "filters": [{"type": "comb"}]})"),
            "preprocessing filter 0 (comb): unknown filter type 'comb' (expected bandpass, highpass, lowpass or notch)");
  EXPECT_EQ(error(R"({"rate_hz": 2000, "filters": [{"type": "notch", "freq_hz": "fifty"}]})"),
            "preprocessing filter 0: 'freq_hz' must be a number");
  EXPECT_NE(error(R"({"rate_hz": 200, "filters": [{"type": "bandpass", "low_hz": 20, "high_hz": 450}]})").find("Nyquist"),
            std::string::npos);
}

}  // namespace
}  // namespace midhmi::signal
