// ResBlock, FE, ChannelAttention, TemporalAttention and the LSTM (BPTT over
// L = 4 with an initial state) against central finite differences in double.
#include <gtest/gtest.h>

#include "gradient_check.hpp"
#include "midhmi/nn/train/channel_attention.hpp"
#include "midhmi/nn/train/feature_extractor.hpp"
#include "midhmi/nn/train/lstm.hpp"
#include "midhmi/nn/train/temporal_attention.hpp"

namespace midhmi::nn::train {
namespace {

using namespace test;

// Random BatchNorm affine parameters, so that the checks do not sit at weight 1, bias 0.
void perturb_batchnorm(BatchNorm1d<double>& bn, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.5, 1.5), v(-0.3, 0.3);
  for (Index i = 0; i < bn.weight().value.size(); ++i) {
    bn.weight().value[i] = u(rng);
    bn.bias().value[i] = v(rng);
    bn.running_mean().value[i] = v(rng);
    bn.running_var().value[i] = u(rng);
  }
}

TEST(BlockGradients, ResBlockInTrainingAndEvalMode) {
  for (bool training : {true, false}) {
    SCOPED_TRACE(training ? "training" : "eval");
    std::mt19937 rng(10);
    const BatchLayout l = BatchLayout::make(3, 6, 1);
    ResBlock<double> block(4, 3);
    Rng init(2);
    block.init(init);
    perturb_batchnorm(block.bn1(), rng);
    perturb_batchnorm(block.bn2(), rng);
    block.set_training(training);
    Matd x = random_batch(4, l, rng);
    const Matd r = random_batch(4, l, rng);
    check_batch_layer(block, "x", x, l, r);
  }
}

TEST(BlockGradients, FeatureExtractorOfTwoBlocks) {
  std::mt19937 rng(11);
  const BatchLayout l = BatchLayout::make(2, 7, 2);
  FeatureExtractor<double> fe(3, 5, 2);
  Rng init(3);
  fe.init(init);
  Matd x = random_batch(3, l, rng);
  const Matd r = random_batch(3, l, rng);
  const auto s = state_of(fe);
  EXPECT_EQ(s.entries().size(), 2u * 14u);  // per block: 2 convs x 2, 2 BNs x 5
  check_batch_layer(fe, "x", x, l, r);
  // need_dx = false still gives every parameter gradient.
  const auto before = s.parameters()[0]->grad;
  s.zero_grad();
  fe.forward(x, l, serial_pool());
  EXPECT_EQ(fe.backward(r, serial_pool(), false).size(), 0);
  EXPECT_LT((s.parameters()[0]->grad - before).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(BlockGradients, ChannelAttention) {
  std::mt19937 rng(12);
  const BatchLayout l = BatchLayout::make(3, 5, 1);
  ChannelAttention<double> att(6, 2);
  EXPECT_EQ(att.hidden(), 3);
  Rng init(4);
  att.init(init);
  Matd f = random_batch(6, l, rng, -2, 2);
  const Matd r = random_batch(6, l, rng);
  check_batch_layer(att, "f", f, l, r);
}

TEST(BlockGradients, TemporalAttention) {
  for (int kt : {3, 7}) {
    SCOPED_TRACE("kernel " + std::to_string(kt));
    std::mt19937 rng(13);
    const BatchLayout l = BatchLayout::make(3, 6, kt / 2);
    TemporalAttention<double> att(kt);
    Rng init(5);
    att.init(init);
    Matd f = random_batch(4, l, rng, -2, 2);
    const Matd r = random_batch(4, l, rng);
    auto loss = [&] { return weighted_sum(att.forward(f, l, serial_pool()), r); };
    const auto s = state_of(att);
    s.zero_grad();
    const Matd y = att.forward(f, l, serial_pool());
    EXPECT_EQ(y.col(0).cwiseAbs().maxCoeff(), 0.0);  // padding stays zero
    const Matd df = att.backward(r, serial_pool());
    EXPECT_TRUE(batch_gradient_matches("f", f, l, df, loss));
    check_parameters(s, loss);
  }
}

TEST(BlockGradients, LstmBackpropagationThroughTimeWithAnInitialState) {
  std::mt19937 rng(14);
  const int in = 3, H = 4, S = 2, L = 4;
  Lstm<double> lstm(in, H);
  Rng init(6);
  lstm.init(init);
  Matd x = random_matrix(in, S * L, rng, -2, 2);
  Matd h0 = random_matrix(H, S, rng), c0 = random_matrix(H, S, rng);
  const Matd r = random_matrix(H, S * L, rng), rh = random_matrix(H, S, rng), rc = random_matrix(H, S, rng);
  // The loss reads every step's h and the final state (h_n, c_n).
  auto loss = [&] {
    const double a = weighted_sum(lstm.forward(x, S, h0, c0, serial_pool()), r);
    return a + weighted_sum(lstm.h_n(), rh) + weighted_sum(lstm.c_n(), rc);
  };
  const auto s = state_of(lstm);
  s.zero_grad();
  loss();
  const Matd dx = lstm.backward(r, rh, rc, serial_pool());
  const Matd dh0 = lstm.dh0(), dc0 = lstm.dc0();
  EXPECT_TRUE(gradient_matches("x", x.data(), x.size(), flat(dx), loss, 1e-6, 100));
  EXPECT_TRUE(gradient_matches("h0", h0.data(), h0.size(), flat(dh0), loss, 1e-6, 100));
  EXPECT_TRUE(gradient_matches("c0", c0.data(), c0.size(), flat(dc0), loss, 1e-6, 100));
  check_parameters(s, loss, 1e-6, 40);
  // The two biases enter the gates as one sum: equal gradients.
  EXPECT_EQ((lstm.bias_ih().grad - lstm.bias_hh().grad).cwiseAbs().maxCoeff(), 0.0);
}

TEST(BlockGradients, LstmWithAZeroStateByDefault) {
  std::mt19937 rng(15);
  Lstm<double> lstm(2, 3);
  Rng init(7);
  lstm.init(init);
  const Matd x = random_matrix(2, 2 * 3, rng);
  const Matd a = lstm.forward(x, 2, serial_pool());
  const Matd b = lstm.forward(x, 2, Matd::Zero(3, 2), Matd::Zero(3, 2), serial_pool());
  EXPECT_EQ((a - b).cwiseAbs().maxCoeff(), 0.0);
  // A sequence is independent of the others in the batch.
  const Matd one = lstm.forward(x.leftCols(3), 1, serial_pool());
  EXPECT_LT((one - a.leftCols(3)).cwiseAbs().maxCoeff(), 1e-15);
}

}  // namespace
}  // namespace midhmi::nn::train
