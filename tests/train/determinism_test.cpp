// Reproducibility of the networks in training form: the same seed gives the
// same parameters; the same inputs give bit-identical outputs and gradients
// at a given thread count (1 vs 1, 2 vs 2, across runs and across network
// instances), and results close to rounding across thread counts (1 vs 2).
#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "midhmi/train/adfnet.hpp"
#include "midhmi/train/mcfnet.hpp"
#include "midhmi/train/stationarity_mlp.hpp"
#include "seeded_batch.hpp"

namespace midhmi::train {
namespace {

using nn::train::test::seeded_batch;

/// Outputs, every gradient and every buffer, concatenated.
template <class Net>
std::vector<float> everything(Net& net, const Mat<float>& out) {
  std::vector<float> v(out.data(), out.data() + out.size());
  const auto state = net.state_dict();  // entries() refers into it
  for (const auto& e : state.entries()) {
    if (e.counter) continue;
    v.insert(v.end(), e.tensor->value.data(), e.tensor->value.data() + e.tensor->value.size());
    v.insert(v.end(), e.tensor->grad.data(), e.tensor->grad.data() + e.tensor->grad.size());
  }
  return v;
}

double max_relative_difference(const std::vector<float>& a, const std::vector<float>& b) {
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, std::abs(double(a[i]) - double(b[i])) / std::max(1.0, std::abs(double(b[i]))));
  return worst;
}

// What each network promises of `run(threads)`: bit-identical across runs at
// one thread and at two, and within rounding between one thread and two.
void expect_bit_identical_at_a_given_thread_count(const std::function<std::vector<float>(int)>& run) {
  const auto one = run(1), two = run(2);
  EXPECT_EQ(one, run(1));
  EXPECT_EQ(two, run(2));
  EXPECT_LT(max_relative_difference(one, two), 1e-4);
}

models::AdfConfig medium_adf() {
  models::AdfConfig c;
  c.emg_channels = 16;
  c.hidden = 32;
  return c;
}

// Two training steps' worth of forward + backward with dropout.
std::vector<float> adf_run(int threads) {
  ThreadPool pool(threads);
  AdfNetTrain<float> net(medium_adf(), 123, 0.3);
  net.set_thread_pool(pool);
  const BatchLayout l = net.layout(8, 60);  // 512 columns: the products and BatchNorm split in two
  const Mat<float> emg = seeded_batch<float>(16, l, 1), quat = seeded_batch<float>(4, l, 2);
  Mat<float> d(8, 8);
  for (Index i = 0; i < d.size(); ++i) d.data()[i] = float((i % 5) - 2) * 0.1f;
  Mat<float> logits;
  for (int step = 0; step < 2; ++step) {
    net.zero_grad();
    logits = net.forward(emg, quat, l);
    net.backward(d);
  }
  return everything(net, logits);
}

TEST(Determinism, SameSeedSameParameters) {
  AdfNetTrain<float> a(medium_adf(), 5), b(medium_adf(), 5), c(medium_adf(), 6);
  const auto sa = a.state_dict(), sb = b.state_dict(), sc = c.state_dict();
  bool any_difference = false;
  for (std::size_t i = 0; i < sa.entries().size(); ++i) {
    if (!sa.entries()[i].tensor) continue;
    EXPECT_EQ(sa.entries()[i].tensor->value, sb.entries()[i].tensor->value) << sa.entries()[i].name;
    any_difference |= sa.entries()[i].tensor->value != sc.entries()[i].tensor->value;
  }
  EXPECT_TRUE(any_difference);
  // PyTorch's distributions: U(-1/sqrt(fan_in), 1/sqrt(fan_in)), BatchNorm 1 and 0, fusion [0.5, 0.5].
  const auto& w = sa.at("adf.fe_emg.blocks.0.conv1.weight").tensor->value;
  const float bound = 1.f / std::sqrt(16.f * 5.f);
  EXPECT_LE(w.cwiseAbs().maxCoeff(), bound);
  EXPECT_GT(w.cwiseAbs().maxCoeff(), 0.9f * bound);
  EXPECT_NEAR(w.mean(), 0.f, 0.1f * bound);
  EXPECT_EQ(sa.at("adf.fe_emg.blocks.0.bn1.weight").tensor->value, Vec<float>::Ones(16));
  EXPECT_EQ(sa.at("adf.fe_emg.blocks.0.bn1.running_var").tensor->value, Vec<float>::Ones(16));
  EXPECT_EQ(sa.at("adf.fusion_weight").tensor->value, Vec<float>::Constant(2, 0.5f));
  McfNetTrain<float> m(models::McfConfig{}, 5);
  const auto& wih = m.state_dict().at("mcf.CG.lstm.weight_ih_l0").tensor->value;
  EXPECT_LE(wih.cwiseAbs().maxCoeff(), 1.f / 8.f);  // 1 / sqrt(H), H = 64
  EXPECT_GT(wih.cwiseAbs().maxCoeff(), 0.9f / 8.f);
}

TEST(Determinism, AdfNetBitIdenticalAtAGivenThreadCount) {
  expect_bit_identical_at_a_given_thread_count(adf_run);
}

std::vector<float> mcf_run(int threads) {
  ThreadPool pool(threads);
  models::McfConfig c;
  c.emg_channels = 16;
  c.lstm_hidden = 16;
  McfNetTrain<float> net(c, 321);
  net.set_thread_pool(pool);
  const BatchLayout l = net.layout(8, 60);
  const Mat<float> emg = seeded_batch<float>(16, l, 3), quat = seeded_batch<float>(4, l, 4);
  net.zero_grad();
  const Mat<float> force = net.forward(emg, quat, l, 2);
  net.backward(Mat<float>::Constant(1, 8, 0.25f));
  return everything(net, force);
}

TEST(Determinism, McfNetBitIdenticalAtAGivenThreadCount) {
  expect_bit_identical_at_a_given_thread_count(mcf_run);
}

std::vector<float> mlp_run(int threads) {
  ThreadPool pool(threads);
  StationarityMlpTrain<float> net(7);
  net.set_thread_pool(pool);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-3.f, 3.f);
  const Mat<float> x = Mat<float>::NullaryExpr(36, 1024, [&] { return u(rng); });  // the Linear products split
  net.zero_grad();
  const Mat<float> logits = net.forward(x);
  net.backward(Mat<float>::Constant(2, 1024, 0.01f));
  return everything(net, logits);
}

TEST(Determinism, StationarityMlpBitIdenticalAtAGivenThreadCount) {
  expect_bit_identical_at_a_given_thread_count(mlp_run);
}

}  // namespace
}  // namespace midhmi::train
