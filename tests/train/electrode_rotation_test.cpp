// Re-indexing a network's sEMG channels: for every ADF-Net fusion and both
// MCF-Nets, the permuted network on the permuted input gives the original
// network's output on the original input; a ring rotation is the
// permutation an armband turned by whole electrodes makes.
#include <gtest/gtest.h>

#include <random>

#include "midhmi/train/adfnet.hpp"
#include "midhmi/train/electrode_rotation.hpp"
#include "midhmi/train/mcfnet.hpp"

namespace midhmi::train {
namespace {

using nn::train::zero_batch;

// Eval mode on BatchNorm statistics that differ per channel, so that a
// mismatched permutation would show.
template <class Net>
void randomise_statistics(Net& net, const std::string& prefix, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0.5f, 1.5f), v(-0.2f, 0.2f);
  for (const auto& e : net.state_dict(prefix).entries()) {
    if (!e.tensor) continue;
    for (Index i = 0; i < e.tensor->value.size(); ++i) {
      float& x = e.tensor->value[i];
      if (e.name.find("running_mean") != std::string::npos) x += v(rng);
      else if (e.name.find("running_var") != std::string::npos) x *= u(rng);
      else if (e.name.find("norm.emg_min") != std::string::npos) x -= u(rng);
      else if (e.name.find("norm.emg_max") != std::string::npos) x += u(rng);
    }
  }
  net.set_training(false);
}

Mat<float> random_windows(int rows, const BatchLayout& l, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  Mat<float> m = zero_batch<float>(rows, l);
  for (int w = 0; w < l.n; ++w) window(m, l, w) = Mat<float>::NullaryExpr(rows, l.t, [&] { return u(rng); });
  return m;
}

// x[perm[i]] = u[i]: the original order from the new one.
Mat<float> to_original(const Mat<float>& u, const std::vector<int>& perm) {
  Mat<float> x = u;
  for (std::size_t i = 0; i < perm.size(); ++i) x.row(perm[i]) = u.row(Index(i));
  return x;
}

TEST(ElectrodeRotation, RingRotationTurnsEachRing) {
  EXPECT_EQ(ring_rotation({1, 8}, 3), (std::vector<int>{3, 4, 5, 6, 7, 0, 1, 2}));
  EXPECT_EQ(ring_rotation({2, 3}, -1), (std::vector<int>{2, 0, 1, 5, 3, 4}));
}

TEST(ElectrodeRotation, APermutedAdfNetOnPermutedInputIsTheOriginal) {
  const std::vector<int> perm = {5, 0, 7, 1, 2, 6, 3, 4};
  for (const auto fusion : {models::AdfFusion::emg_only, models::AdfFusion::dual, models::AdfFusion::data, models::AdfFusion::feature}) {
    SCOPED_TRACE(models::to_string(fusion));
    models::AdfConfig c;
    c.emg_channels = 8;
    c.classes = {"a", "b", "c"};
    c.fusion = fusion;
    c.hidden = 16;
    AdfNetTrain<float> net(c, 3);
    std::mt19937 rng(4);
    randomise_statistics(net, "adf", rng);
    const BatchLayout l = net.layout(3, 20);
    const Mat<float> u = random_windows(8, l, rng), q = random_windows(4, l, rng);
    const Mat<float> before = net.forward(to_original(u, perm), q, l);
    EXPECT_GT((net.forward(u, q, l) - before).cwiseAbs().maxCoeff(), 1e-3f);  // the order matters
    permute_emg_channels(net.state_dict(), "adf", 8, perm);
    const Mat<float> after = net.forward(u, q, l);
    EXPECT_LT((after - before).cwiseAbs().maxCoeff(), 1e-4f * std::max(1.f, before.cwiseAbs().maxCoeff()));
  }
}

TEST(ElectrodeRotation, APermutedMcfNetOnPermutedInputIsTheOriginal) {
  const std::vector<int> perm = ring_rotation({1, 8}, 2);
  for (const auto fusion : {models::McfFusion::emg_only, models::McfFusion::dual}) {
    models::McfConfig c;
    c.gesture = "CG";
    c.emg_channels = 8;
    c.lstm_hidden = 8;
    c.fusion = fusion;
    McfNetTrain<float> net(c, 5);
    std::mt19937 rng(6);
    randomise_statistics(net, "mcf.CG", rng);
    const BatchLayout l = net.layout(4, 20);
    const Mat<float> u = random_windows(8, l, rng), q = random_windows(4, l, rng);
    const Mat<float> before = net.forward(to_original(u, perm), q, l, 2);
    permute_emg_channels(net.state_dict(), "mcf.CG", 8, perm);
    const Mat<float> after = net.forward(u, q, l, 2);
    EXPECT_LT((after - before).cwiseAbs().maxCoeff(), 1e-4f * std::max(1.f, before.cwiseAbs().maxCoeff()));
  }
}

}  // namespace
}  // namespace midhmi::train
