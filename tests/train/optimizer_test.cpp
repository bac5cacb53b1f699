// Losses, Adam/AdamW, clipping and schedules against hand-computed values.
#include <gtest/gtest.h>

#include "midhmi/train/losses.hpp"
#include "midhmi/train/optimizer.hpp"

namespace midhmi::train {
namespace {

TEST(Losses, CrossEntropyWeightedMeanByHand) {
  Eigen::MatrixXd z(3, 2);
  z << 1, 0, 2, 0, 3, 0;  // window 0: logits 1, 2, 3; window 1: all zero
  const Eigen::VectorXd w = (Eigen::VectorXd(3) << 1.0, 2.0, 0.5).finished();
  const auto r = cross_entropy(z, {2, 1}, w);
  const double l0 = -(3 - std::log(std::exp(1) + std::exp(2) + std::exp(3)));  // -log softmax[2]
  const double l1 = std::log(3.0);
  EXPECT_NEAR(r.loss, (0.5 * l0 + 2.0 * l1) / 2.5, 1e-14);
  // d/dz = w_y (softmax - onehot) / sum w
  const double s = std::exp(1) + std::exp(2) + std::exp(3);
  EXPECT_NEAR(r.grad(0, 0), 0.5 * (std::exp(1) / s) / 2.5, 1e-14);
  EXPECT_NEAR(r.grad(2, 0), 0.5 * (std::exp(3) / s - 1) / 2.5, 1e-14);
  EXPECT_NEAR(r.grad(1, 1), 2.0 * (1.0 / 3 - 1) / 2.5, 1e-14);
  EXPECT_NEAR(r.grad.col(0).sum(), 0.0, 1e-15);
  EXPECT_THROW(cross_entropy(z, {3, 0}), ConfigError);
}

TEST(Losses, NormalisedMseByHand) {
  Eigen::MatrixXd f(1, 2), t(1, 2);
  f << 12, 5;
  t << 10, 6;
  const auto r = normalised_mse(f, t, 2.0);
  EXPECT_NEAR(r.loss, (1.0 + 0.25) / 2, 1e-15);  // ((12-10)/2)^2, ((5-6)/2)^2
  EXPECT_NEAR(r.grad(0, 0), 2 * 1.0 / (2.0 * 2), 1e-15);
  EXPECT_NEAR(r.grad(0, 1), 2 * -0.5 / (2.0 * 2), 1e-15);
}

TEST(Adam, FirstStepsByHand) {
  // On the first step m_hat = g and v_hat = g^2, so p moves by lr g / (|g| + eps') = ~lr sign(g).
  std::vector<double> p = {1.0, -2.0}, g = {0.5, -4.0};
  Adam<double> adam({.lr = 0.1});
  adam.add(p.data(), g.data(), 2);
  adam.step();
  EXPECT_NEAR(p[0], 1.0 - 0.1 * 0.5 / (0.5 + 1e-8), 1e-15);
  EXPECT_NEAR(p[1], -2.0 + 0.1 * 4.0 / (4.0 + 1e-8), 1e-15);
  // Second step with the same gradient: m = g (0.1 + 0.09) / 0.19 = g, v likewise: the same move again.
  adam.step();
  EXPECT_NEAR(p[0], 1.0 - 2 * 0.1 * 0.5 / (0.5 + 1e-8), 1e-12);
  EXPECT_EQ(adam.steps(), 2);
}

TEST(Adam, ATensorsLearningRateScaleScalesItsStepsAndItsDecay) {
  // PyTorch's parameter groups: the second tensor learns at a quarter of the rate.
  std::vector<double> p = {1.0}, q = {1.0}, g = {0.5};
  Adam<double> adam({.lr = 0.1, .weight_decay = 0.5, .decoupled = true});
  adam.add(p.data(), g.data(), 1);
  adam.add(q.data(), g.data(), 1, 0.25);
  adam.step();
  EXPECT_NEAR(p[0], 1.0 * (1 - 0.1 * 0.5) - 0.1 * 0.5 / (0.5 + 1e-8), 1e-15);
  EXPECT_NEAR(q[0], 1.0 * (1 - 0.025 * 0.5) - 0.025 * 0.5 / (0.5 + 1e-8), 1e-15);
}

TEST(Adam, CoupledAndDecoupledWeightDecay) {
  std::vector<double> a = {2.0}, b = {2.0}, g = {1.0};
  Adam<double> coupled({.lr = 0.1, .weight_decay = 0.5});
  Adam<double> decoupled({.lr = 0.1, .weight_decay = 0.5, .decoupled = true});
  coupled.add(a.data(), g.data(), 1);
  decoupled.add(b.data(), g.data(), 1);
  coupled.step();
  decoupled.step();
  // Coupled: g' = 1 + 0.5 * 2 = 2, one step moves by lr * 2 / 2 = 0.1.
  EXPECT_NEAR(a[0], 2.0 - 0.1, 1e-8);
  // Decoupled: p = 2 (1 - 0.05) = 1.9, then the Adam move of 0.1.
  EXPECT_NEAR(b[0], 1.9 - 0.1, 1e-8);
}

TEST(ClipGradNorm, ScalesToTheMaximumLikeTorch) {
  std::vector<float> g1 = {3.0f, 0.0f}, g2 = {4.0f};
  const double total = clip_grad_norm<float>({{g1.data(), 2}, {g2.data(), 1}}, 1.0);
  EXPECT_NEAR(total, 5.0, 1e-6);
  EXPECT_NEAR(g1[0], 3.0 / (5.0 + 1e-6), 1e-6);
  EXPECT_NEAR(g2[0], 4.0 / (5.0 + 1e-6), 1e-6);
  std::vector<float> small = {0.1f};
  clip_grad_norm<float>({{small.data(), 1}}, 1.0);
  EXPECT_EQ(small[0], 0.1f);
}

TEST(Schedule, CosineAndStep) {
  Schedule c{Schedule::cosine, 1e-3, 1e-5, 10};
  EXPECT_DOUBLE_EQ(c.at(0), 1e-3);
  EXPECT_NEAR(c.at(5), 1e-5 + (1e-3 - 1e-5) * 0.5, 1e-15);
  EXPECT_NEAR(c.at(10), 1e-5, 1e-15);
  Schedule s{Schedule::step, 1e-2, 0, 0, 3, 0.5};
  EXPECT_DOUBLE_EQ(s.at(2), 1e-2);
  EXPECT_DOUBLE_EQ(s.at(3), 5e-3);
  EXPECT_DOUBLE_EQ(s.at(7), 2.5e-3);
}

}  // namespace
}  // namespace midhmi::train
