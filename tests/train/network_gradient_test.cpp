// Every network variant in training form against central finite
// differences in double: every parameter tensor (BatchNorm in training
// mode, with its batch-statistics coupling; dropout with a replayed mask),
// and for MCF-Net the initial LSTM state.
#include <gtest/gtest.h>

#include "gradient_check.hpp"
#include "midhmi/train/adfnet.hpp"
#include "midhmi/train/mcfnet.hpp"
#include "midhmi/train/stationarity_mlp.hpp"

namespace midhmi::train {
namespace {

using namespace nn::train::test;

// Random quaternion columns of both signs (the networks make them canonical).
Matd random_quaternions(const BatchLayout& l, std::mt19937& rng) {
  Matd q = random_batch(4, l, rng);
  for (Index c = 0; c < q.cols(); ++c)
    if (q.col(c).norm() > 0) q.col(c).normalize();
  return q;
}

models::AdfConfig small_adf(models::AdfFusion fusion, bool attention) {
  models::AdfConfig c;
  c.emg_channels = 3;
  c.classes = {"a", "b", "c"};
  c.kernel = 3;
  c.fe_blocks = 2;
  c.attention = attention;
  c.reduction = 2;
  c.hidden = 5;
  c.fusion = fusion;
  return c;
}

TEST(NetworkGradients, AdfNetEveryFusionWithAndWithoutAttention) {
  using F = models::AdfFusion;
  for (F fusion : {F::dual, F::data, F::feature, F::emg_only})
    for (bool att : {true, false}) {
      SCOPED_TRACE(models::to_string(fusion) + (att ? " att" : " noatt"));
      std::mt19937 rng(20);
      AdfNetTrain<double> net(small_adf(fusion, att), 42, 0.2);
      net.set_emg_range(Vecd::Constant(3, -2.0), Vecd::Constant(3, 3.0));
      if (fusion == F::dual) net.fusion_weight().value << 0.7, 0.4;  // away from the symmetric start
      const BatchLayout l = net.layout(3, 5);
      const Matd emg = random_batch(3, l, rng, -2, 3), quat = random_quaternions(l, rng);
      const Matd r = random_matrix(3, 3, rng);
      auto loss = [&] {
        net.set_dropout_seed(5);
        return weighted_sum(net.forward(emg, quat, l), r);
      };
      auto s = net.state_dict();
      net.zero_grad();
      loss();
      net.backward(r);
      check_parameters(s, loss);
    }
}

models::McfConfig small_mcf(models::McfFusion fusion, bool attention) {
  models::McfConfig c;
  c.emg_channels = 3;
  c.kernel = 3;
  c.fe_blocks = 2;
  c.attention = attention;
  c.temporal_kernel = 3;
  c.lstm_hidden = 4;
  c.fusion = fusion;
  return c;
}

TEST(NetworkGradients, McfNetDualAndEmgOnlyThroughTimeWithAnInitialState) {
  using F = models::McfFusion;
  for (F fusion : {F::dual, F::emg_only})
    for (bool att : {true, false}) {
      SCOPED_TRACE(models::to_string(fusion) + (att ? " att" : " noatt"));
      std::mt19937 rng(21);
      McfNetTrain<double> net(small_mcf(fusion, att), 43);
      net.set_emg_range(Vecd::Constant(3, -2.0), Vecd::Constant(3, 3.0));
      net.set_force_scaling(1.7, 0.3);
      const int S = 2, L = 4;
      const BatchLayout l = net.layout(S * L, 5);
      const Matd emg = random_batch(3, l, rng, -2, 3), quat = random_quaternions(l, rng);
      Matd h0 = random_matrix(4, S, rng), c0 = random_matrix(4, S, rng);
      const Matd r = random_matrix(1, S * L, rng), rh = random_matrix(4, S, rng), rc = random_matrix(4, S, rng);
      auto loss = [&] {
        const double a = weighted_sum(net.forward(emg, quat, l, S, h0, c0), r);
        return a + weighted_sum(net.h_n(), rh) + weighted_sum(net.c_n(), rc);
      };
      auto s = net.state_dict();
      net.zero_grad();
      loss();
      net.backward(r, rh, rc);
      const Matd dh0 = net.dh0(), dc0 = net.dc0();
      EXPECT_TRUE(gradient_matches("h0", h0.data(), h0.size(), flat(dh0), loss));
      EXPECT_TRUE(gradient_matches("c0", c0.data(), c0.size(), flat(dc0), loss));
      check_parameters(s, loss);
    }
}

TEST(NetworkGradients, StationarityMlp) {
  std::mt19937 rng(22);
  StationarityMlpTrain<double> mlp(44);
  mlp.set_standardisation(random_matrix(36, 1, rng), random_matrix(36, 1, rng, 0.5, 2.0));
  const Matd x = random_matrix(36, 6, rng, -3, 3);
  const Matd r = random_matrix(2, 6, rng);
  auto loss = [&] { return weighted_sum(mlp.forward(x), r); };
  auto s = mlp.state_dict();
  mlp.zero_grad();
  loss();
  mlp.backward(r);
  check_parameters(s, loss);
}

}  // namespace
}  // namespace midhmi::train
