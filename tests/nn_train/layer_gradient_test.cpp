// Every training-form layer against central finite differences in double:
// the input gradient and every parameter tensor, relative error < 1e-6.
#include <gtest/gtest.h>

#include "gradient_check.hpp"
#include "midhmi/nn/train/activations.hpp"
#include "midhmi/nn/train/batchnorm1d.hpp"
#include "midhmi/nn/train/conv1d.hpp"
#include "midhmi/nn/train/dropout.hpp"
#include "midhmi/nn/train/linear.hpp"
#include "midhmi/nn/train/pooling.hpp"

namespace midhmi::nn::train {
namespace {

using namespace test;

TEST(LayerGradients, Conv1dOddAndEvenKernels) {
  std::mt19937 rng(1);
  for (int k : {1, 2, 3, 4, 5}) {
    SCOPED_TRACE("kernel " + std::to_string(k));
    const BatchLayout l = BatchLayout::make(3, 6, 2);
    Conv1d<double> conv(3, 4, k);
    Rng init(7);
    conv.init(init);
    Matd x = random_batch(3, l, rng);
    const BatchLayout lo = conv.output_layout(l);
    ASSERT_EQ(lo.t, k % 2 ? 6 : 7);
    const Matd r = random_batch(4, lo, rng);
    auto loss = [&] { return weighted_sum(conv.forward(x, l, serial_pool()), r); };
    const auto s = state_of(conv);
    s.zero_grad();
    const Matd y = conv.forward(x, l, serial_pool());
    // Outside the output windows the batch stays zero.
    Matd outside = y;
    for (int w = 0; w < lo.n; ++w) window(outside, lo, w).setZero();
    EXPECT_EQ(outside.cwiseAbs().maxCoeff(), 0.0);
    const Matd dx = conv.backward(r, serial_pool());
    EXPECT_TRUE(batch_gradient_matches("x", x, l, dx, loss));
    check_parameters(s, loss);
  }
}

TEST(LayerGradients, BatchNormTrainingCarriesTheBatchStatistics) {
  std::mt19937 rng(2);
  const BatchLayout l = BatchLayout::make(3, 5, 1);
  BatchNorm1d<double> bn(3);
  bn.weight().value << 1.5, -0.7, 0.9;
  bn.bias().value << 0.1, 0.2, -0.3;
  Matd x = random_batch(3, l, rng, -2, 3);
  const Matd r = random_batch(3, l, rng);
  auto loss = [&] { return weighted_sum(bn.forward(x, l, serial_pool()), r); };
  const auto s = state_of(bn);
  s.zero_grad();
  bn.forward(x, l, serial_pool());
  const Matd dx = bn.backward(r, serial_pool());
  EXPECT_TRUE(batch_gradient_matches("x", x, l, dx, loss, 1e-6, 200));
  check_parameters(s, loss);
  // Without the coupling terms the input gradient would be plainly wrong:
  // the check above sees them.
  const Matd naive =
      (r.array().colwise() * (bn.weight().value.array() / (bn.batch_var().array() + 1e-5).sqrt())).matrix();
  EXPECT_GT((naive - dx).cwiseAbs().maxCoeff(), 1e-2);
}

TEST(LayerGradients, BatchNormEvalUsesTheRunningStatistics) {
  std::mt19937 rng(3);
  const BatchLayout l = BatchLayout::make(2, 4, 1);
  BatchNorm1d<double> bn(3);
  bn.running_mean().value << 0.5, -1.0, 2.0;
  bn.running_var().value << 0.25, 2.0, 1.5;
  bn.weight().value << 1.2, 0.8, -0.5;
  bn.set_training(false);
  Matd x = random_batch(3, l, rng);
  const Matd r = random_batch(3, l, rng);
  auto loss = [&] { return weighted_sum(bn.forward(x, l, serial_pool()), r); };
  const auto s = state_of(bn);
  s.zero_grad();
  const Matd y = bn.forward(x, l, serial_pool());
  EXPECT_NEAR(y(0, l.first(0)), (x(0, l.first(0)) - 0.5) / std::sqrt(0.25 + 1e-5) * 1.2, 1e-12);
  const Matd dx = bn.backward(r, serial_pool());
  EXPECT_TRUE(batch_gradient_matches("x", x, l, dx, loss));
  check_parameters(s, loss);
  EXPECT_EQ(bn.num_batches_tracked().value, 0);  // eval never counts
}

// A Linear layer (parameters from `init_seed`) under the loss sum(r .* fc(x)),
// with a random input x of `columns` columns and random weights r, drawn from
// `rng` in that order.
struct LinearUnderLoss {
  Linear<double> fc;
  Matd x, r;
  LinearUnderLoss(int in, int out, int columns, std::uint64_t init_seed, std::mt19937& rng) : fc(in, out) {
    Rng init(init_seed);
    fc.init(init);
    x = random_matrix(in, columns, rng);
    r = random_matrix(out, columns, rng);
  }
  double loss() { return weighted_sum(fc.forward(x, serial_pool()), r); }
};

TEST(LayerGradients, Linear) {
  std::mt19937 rng(4);
  LinearUnderLoss u(5, 4, 6, 3, rng);
  auto& [fc, x, r] = u;
  auto loss = [&] { return u.loss(); };
  const auto s = state_of(fc);
  s.zero_grad();
  fc.forward(x, serial_pool());
  const Matd dx = fc.backward(r, serial_pool());
  EXPECT_TRUE(gradient_matches("x", x.data(), x.size(), flat(dx), loss, 1e-6, 60));
  check_parameters(s, loss, 1e-6, 60);
}

TEST(LayerGradients, ReluAwayFromItsKink) {
  std::mt19937 rng(5);
  Matd x = random_matrix(4, 7, rng, 0.1, 1.0);
  for (Index i = 0; i < x.size(); i += 2) x.data()[i] = -x.data()[i];  // half negative, none near 0
  const Matd r = random_matrix(4, 7, rng);
  Relu<double> relu;
  auto loss = [&] { return weighted_sum(relu.forward(x, serial_pool()), r); };
  relu.forward(x, serial_pool());
  const Matd dx = relu.backward(r, serial_pool());
  EXPECT_TRUE(gradient_matches("x", x.data(), x.size(), flat(dx), loss, 1e-6, 100));
  EXPECT_EQ(dx(0, 0), 0.0);      // negative input
  EXPECT_EQ(dx(1, 0), r(1, 0));  // positive input
}

TEST(LayerGradients, SigmoidAndItsBatchForm) {
  std::mt19937 rng(6);
  Matd x = random_matrix(3, 5, rng, -3, 3);
  const Matd r = random_matrix(3, 5, rng);
  Sigmoid<double> sig;
  auto loss = [&] { return weighted_sum(sig.forward(x), r); };
  sig.forward(x);
  const Matd dx = sig.backward(r);
  EXPECT_TRUE(gradient_matches("x", x.data(), x.size(), flat(dx), loss, 1e-6, 100));
  const BatchLayout l = BatchLayout::make(2, 3, 1);
  const Matd y = sig.forward(Matd::Zero(1, l.cols()), l);
  EXPECT_EQ(y(0, 0), 0.0);           // padding re-zeroed
  EXPECT_EQ(y(0, l.first(0)), 0.5);  // sigmoid(0) inside a window
}

TEST(LayerGradients, DropoutWithAReplayedMask) {
  std::mt19937 rng(7);
  Matd x = random_matrix(6, 8, rng);
  const Matd r = random_matrix(6, 8, rng);
  Dropout<double> drop(0.3, 11);
  auto loss = [&] {
    drop.reseed(99);
    return weighted_sum(drop.forward(x), r);
  };
  loss();
  const Matd dx = drop.backward(r);
  EXPECT_TRUE(gradient_matches("x", x.data(), x.size(), flat(dx), loss, 1e-6, 100));
  // Kept values are scaled by 1 / (1 - p), dropped ones are zero.
  drop.reseed(99);
  const Matd y = drop.forward(x);
  for (Index i = 0; i < y.size(); ++i)
    EXPECT_TRUE(y.data()[i] == 0.0 || std::abs(y.data()[i] - x.data()[i] / 0.7) < 1e-15);
}

TEST(LayerGradients, DropoutStatisticsAndEvalIdentity) {
  Dropout<float> drop(0.25, 5);
  const Mat<float> x = Mat<float>::Ones(100, 200);
  const Mat<float> y = drop.forward(x);
  const double kept = double((y.array() != 0.f).count()) / double(y.size());
  EXPECT_NEAR(kept, 0.75, 0.01);                                // 20000 draws: sd 0.003
  EXPECT_NEAR(double(y.sum()) / double(y.size()), 1.0, 0.015);  // inverted: the mean is kept
  const Mat<float> y2 = drop.forward(x);
  EXPECT_GT((y - y2).cwiseAbs().maxCoeff(), 0.f);  // a new mask each call
  drop.set_training(false);
  EXPECT_EQ((drop.forward(x) - x).cwiseAbs().maxCoeff(), 0.f);
  EXPECT_EQ((drop.backward(x) - x).cwiseAbs().maxCoeff(), 0.f);
  Dropout<float> all(1.0, 1);
  EXPECT_EQ(all.forward(x).cwiseAbs().maxCoeff(), 0.f);
  EXPECT_THROW(Dropout<float>(1.5), ConfigError);
}

TEST(LayerGradients, MeanOverTimeAndConcat) {
  std::mt19937 rng(8);
  const BatchLayout l = BatchLayout::make(3, 4, 2);
  Matd a = random_batch(2, l, rng), b = random_batch(3, l, rng);
  const Matd r = random_matrix(5, 3, rng);
  ChannelConcat<double> cat;
  MeanOverTime<double> mean;
  auto loss = [&] { return weighted_sum(mean.forward(cat.forward(a, b), l), r); };
  loss();
  const Matd z = mean.output();
  EXPECT_NEAR(z(3, 1), window(b, l, 1).row(1).mean(), 1e-15);
  const Matd d = mean.backward(r);
  const Matd da = cat.grad_a(d), db = cat.grad_b(d);
  EXPECT_TRUE(batch_gradient_matches("a", a, l, da, loss));
  EXPECT_TRUE(batch_gradient_matches("b", b, l, db, loss));
  EXPECT_EQ(d(0, 0), 0.0);  // padding
  EXPECT_NEAR(d(0, l.first(2)), r(0, 2) / 4, 1e-15);
}

}  // namespace
}  // namespace midhmi::nn::train

namespace midhmi::nn::train {
namespace {

using namespace test;

TEST(GradientCheck, RejectsAGradientOffByATenthOfAPercent) {
  std::mt19937 rng(9);
  LinearUnderLoss u(4, 3, 5, 1, rng);
  auto& [fc, x, r] = u;
  auto loss = [&] { return u.loss(); };
  fc.forward(x, serial_pool());
  const Vecd dx = flat(fc.backward(r, serial_pool()));
  const GradientReport good = finite_differences(
      x.data(),
      [&] {
        std::vector<Index> all;
        for (Index i = 0; i < x.size(); ++i) all.push_back(i);
        return all;
      }(),
      dx, loss);
  EXPECT_LT(good.relative_error, 1e-8);
  EXPECT_EQ(good.skipped, 0);
  EXPECT_FALSE(gradient_matches("x", x.data(), x.size(), Vecd(dx * 1.001), loss));
}

}  // namespace
}  // namespace midhmi::nn::train
