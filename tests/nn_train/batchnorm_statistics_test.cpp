// BatchNorm1d's running statistics against a case worked by hand
// (PyTorch's rule: momentum 0.1, the UNBIASED batch variance, count + 1),
// and the batch statistics ignoring the zero padding.
#include <gtest/gtest.h>

#include "midhmi/nn/train/batchnorm1d.hpp"

namespace midhmi::nn::train {
namespace {

TEST(BatchNormStatistics, RunningStatisticsByHand) {
  // Two windows of 2 samples, 2 channels, 1 padding column per side:
  //   channel 0 values 1, 2, 3, 6: mean 3, biased var (4+1+0+9)/4 = 3.5, unbiased 14/3
  //   channel 1 values 0, 0, 4, 4: mean 2, biased var 4, unbiased 16/3
  const BatchLayout l = BatchLayout::make(2, 2, 1);
  Mat<double> x = Mat<double>::Zero(2, l.cols());
  window(x, l, 0) << 1, 2, 0, 0;
  window(x, l, 1) << 3, 6, 4, 4;
  BatchNorm1d<double> bn(2);
  bn.running_mean().value << 1.0, -1.0;
  bn.running_var().value << 2.0, 0.5;
  bn.num_batches_tracked().value = 7;
  const Mat<double> y = bn.forward(x, l, serial_pool());

  EXPECT_DOUBLE_EQ(bn.batch_mean()[0], 3.0);
  EXPECT_DOUBLE_EQ(bn.batch_var()[0], 3.5);
  EXPECT_DOUBLE_EQ(bn.batch_mean()[1], 2.0);
  EXPECT_DOUBLE_EQ(bn.batch_var()[1], 4.0);
  EXPECT_NEAR(bn.running_mean().value[0], 0.9 * 1.0 + 0.1 * 3.0, 1e-15);
  EXPECT_NEAR(bn.running_mean().value[1], 0.9 * -1.0 + 0.1 * 2.0, 1e-15);
  EXPECT_NEAR(bn.running_var().value[0], 0.9 * 2.0 + 0.1 * 14.0 / 3.0, 1e-15);
  EXPECT_NEAR(bn.running_var().value[1], 0.9 * 0.5 + 0.1 * 16.0 / 3.0, 1e-15);
  EXPECT_EQ(bn.num_batches_tracked().value, 8);

  // The output normalises with the biased variance; the padding stays zero.
  EXPECT_NEAR(y(0, l.first(1) + 1), (6.0 - 3.0) / std::sqrt(3.5 + 1e-5), 1e-12);
  EXPECT_NEAR(y(1, l.first(0)), (0.0 - 2.0) / std::sqrt(4.0 + 1e-5), 1e-12);
  EXPECT_EQ(y.col(0).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(y.col(l.first(0) + 2).cwiseAbs().maxCoeff(), 0.0);

  // Eval mode uses (and leaves) the running statistics.
  bn.set_training(false);
  const Mat<double> e = bn.forward(x, l, serial_pool());
  EXPECT_NEAR(e(0, l.first(0)), (1.0 - 1.2) / std::sqrt(0.9 * 2.0 + 0.1 * 14.0 / 3.0 + 1e-5), 1e-12);
  EXPECT_EQ(bn.num_batches_tracked().value, 8);
}

TEST(BatchNormStatistics, ASingleValuePerChannelIsRejectedInTraining) {
  const BatchLayout l = BatchLayout::make(1, 1, 0);
  BatchNorm1d<float> bn(3);
  EXPECT_THROW(bn.forward(Mat<float>::Ones(3, 1), l, serial_pool()), ConfigError);
  bn.set_training(false);
  EXPECT_NO_THROW(bn.forward(Mat<float>::Ones(3, 1), l, serial_pool()));
}

TEST(BatchNormStatistics, MomentumFromTheDefaultStart) {
  // From running_mean 0, running_var 1, ten identical batches move the
  // mean to m (1 - 0.9^10) and the variance to v_u + (1 - v_u) 0.9^10.
  const BatchLayout l = BatchLayout::make(4, 5, 2);
  Mat<double> x = Mat<double>::Zero(1, l.cols());
  for (int w = 0; w < l.n; ++w)
    for (int t = 0; t < l.t; ++t) x(0, l.first(w) + t) = 2.0 + 0.1 * (w * l.t + t);
  BatchNorm1d<double> bn(1);
  for (int i = 0; i < 10; ++i) bn.forward(x, l, serial_pool());
  const double m = bn.batch_mean()[0], vu = bn.batch_var()[0] * 20.0 / 19.0;
  EXPECT_NEAR(m, 2.0 + 0.1 * 9.5, 1e-12);
  EXPECT_NEAR(bn.running_mean().value[0], m * (1 - std::pow(0.9, 10)), 1e-12);
  EXPECT_NEAR(bn.running_var().value[0], vu + (1 - vu) * std::pow(0.9, 10), 1e-12);
  EXPECT_EQ(bn.num_batches_tracked().value, 10);
}

TEST(BatchNormStatistics, CumulativeModeAveragesTheBatchesSinceAReset) {
  // PyTorch's momentum=None after reset_running_stats(): batch means 2 and
  // 5 give a running mean of 3.5, and the variance the mean of the unbiased
  // batch variances 2/3 and 8/3.
  const BatchLayout l = BatchLayout::make(1, 4, 1);
  Mat<double> a = Mat<double>::Zero(1, l.cols()), b = Mat<double>::Zero(1, l.cols());
  window(a, l, 0) << 1, 2, 2, 3;  // mean 2, unbiased var 2/3
  window(b, l, 0) << 3, 5, 5, 7;  // mean 5, unbiased var 8/3
  BatchNorm1d<double> bn(1);
  bn.forward(a, l, serial_pool());  // momentum 0.1 before the reset
  bn.reset_running_stats();
  EXPECT_EQ(bn.running_mean().value[0], 0.0);
  EXPECT_EQ(bn.running_var().value[0], 1.0);
  EXPECT_EQ(bn.num_batches_tracked().value, 0);
  bn.set_cumulative(true);
  bn.forward(a, l, serial_pool());
  EXPECT_NEAR(bn.running_mean().value[0], 2.0, 1e-15);  // the first batch replaces the reset values
  EXPECT_NEAR(bn.running_var().value[0], 2.0 / 3.0, 1e-15);
  bn.forward(b, l, serial_pool());
  EXPECT_NEAR(bn.running_mean().value[0], 3.5, 1e-15);
  EXPECT_NEAR(bn.running_var().value[0], (2.0 / 3.0 + 8.0 / 3.0) / 2, 1e-15);
  EXPECT_EQ(bn.num_batches_tracked().value, 2);
  bn.set_cumulative(false);  // back to momentum 0.1
  bn.forward(b, l, serial_pool());
  EXPECT_NEAR(bn.running_mean().value[0], 0.9 * 3.5 + 0.1 * 5.0, 1e-15);
}

}  // namespace
}  // namespace midhmi::nn::train
