// One training step of each network against PyTorch (tests/fixtures/train_*,
// written by python/make_train_fixtures.py): the loss of the training-mode
// forward, every parameter's gradient, the BatchNorm running statistics,
// gradient clipping and one Adam and AdamW step, all in float64.
#include <gtest/gtest.h>

#include "fixture.hpp"
#include "midhmi/models/adfnet.hpp"
#include "midhmi/models/mcfnet.hpp"
#include "midhmi/train/adfnet.hpp"
#include "midhmi/train/export.hpp"
#include "midhmi/train/mcfnet.hpp"
#include "midhmi/train/stationarity_mlp.hpp"
#include "midhmi/train/losses.hpp"
#include "midhmi/train/optimizer.hpp"

namespace midhmi::train {
namespace {

using midhmi::test::Fixture;
using nn::train::BatchLayout;
using nn::train::StateDict;

template <class T>
nn::Mat<T> fixture_batch(const Fixture& f, const std::string& name, const BatchLayout& l) {
  const auto& s = f.shape("input." + name);
  const auto x = f.input(name);
  const std::int64_t c = s[s.size() - 2], t = s.back();
  nn::Mat<T> b = nn::train::zero_batch<T>(c, l);
  for (int w = 0; w < l.n; ++w) nn::train::put_window<T>(b, l, w, Fixture::window<T>(x, w, c, t));
  return b;
}

std::vector<int> targets_of(const Fixture& f) {
  std::vector<int> y;
  for (const auto v : f.file().values<std::int64_t>("input.target")) y.push_back(int(v));
  return y;
}

// |got - want| <= tol (max |want| of the tensor, at least 1): a gradient
// whose exact value is zero (a bias before a BatchNorm) is rounding noise in
// both and passes at any scale.
::testing::AssertionResult close(const nn::Vec<double>& got, const std::vector<double>& want, double tol) {
  if (std::size_t(got.size()) != want.size()) return ::testing::AssertionFailure() << got.size() << " values, want " << want.size();
  double scale = 1;
  for (const double w : want) scale = std::max(scale, std::abs(w));
  for (std::size_t i = 0; i < want.size(); ++i)
    if (!(std::abs(got[Eigen::Index(i)] - want[i]) <= tol * scale))
      return ::testing::AssertionFailure() << "element " << i << ": " << got[Eigen::Index(i)] << ", PyTorch " << want[i];
  return ::testing::AssertionSuccess();
}

// The gradients, running statistics, clipping and optimiser steps of a
// network whose backward has run.
void check_after_backward(const Fixture& f, const StateDict<double>& state) {
  int grads = 0, running = 0;
  for (const auto& e : state.entries()) {
    SCOPED_TRACE(e.name);
    if (e.kind == StateDict<double>::Kind::parameter) {
      EXPECT_TRUE(close(e.tensor->grad, f.file().values<double>("grad." + e.name), 1e-9));
      ++grads;
    } else if (f.file().find("running." + e.name)) {
      if (e.kind == StateDict<double>::Kind::counter) {
        EXPECT_EQ(e.counter->value, f.file().values<std::int64_t>("running." + e.name)[0]);
      } else {
        EXPECT_TRUE(close(e.tensor->value, f.file().values<double>("running." + e.name), 1e-10));
      }
      ++running;
    }
  }
  EXPECT_GT(grads, 0);
  std::size_t expected_running = 0;
  for (const auto& t : f.file().tensors()) expected_running += t.name.rfind("running.", 0) == 0;
  EXPECT_EQ(std::size_t(running), expected_running);

  // Clipping and the optimisers, from the initial parameters and PyTorch's
  // own gradients (the update rule alone, not the backward pass again).
  std::vector<std::vector<double>> p_adam, p_adamw, g;
  for (const auto& e : state.entries()) {
    if (e.kind != StateDict<double>::Kind::parameter) continue;
    std::vector<double> start = f.file().values<double>(e.name);
    p_adam.push_back(start);
    p_adamw.push_back(start);
    g.push_back(f.file().values<double>("grad." + e.name));
  }
  Adam<double> adam({.lr = 1e-3});
  Adam<double> adamw({.lr = 1e-3, .weight_decay = 0.01, .decoupled = true});
  std::vector<std::pair<double*, Eigen::Index>> clip;
  std::vector<std::vector<double>> g_clip = g;
  for (std::size_t i = 0; i < g.size(); ++i) {
    adam.add(p_adam[i].data(), g[i].data(), Eigen::Index(g[i].size()));
    adamw.add(p_adamw[i].data(), g[i].data(), Eigen::Index(g[i].size()));
    clip.push_back({g_clip[i].data(), Eigen::Index(g_clip[i].size())});
  }
  adam.step();
  adamw.step();
  const double total = clip_grad_norm<double>(clip, 0.5);
  EXPECT_NEAR(total, f.file().values<double>("expected.grad_norm")[0], 1e-12 * total);
  std::size_t i = 0;
  for (const auto& e : state.entries()) {
    if (e.kind != StateDict<double>::Kind::parameter) continue;
    SCOPED_TRACE(e.name);
    auto vec = [](const std::vector<double>& v) { return nn::Vec<double>(Eigen::Map<const nn::Vec<double>>(v.data(), Eigen::Index(v.size()))); };
    EXPECT_TRUE(close(vec(p_adam[i]), f.file().values<double>("adam." + e.name), 1e-12));
    EXPECT_TRUE(close(vec(p_adamw[i]), f.file().values<double>("adamw." + e.name), 1e-12));
    EXPECT_TRUE(close(vec(g_clip[i]), f.file().values<double>("clip." + e.name), 1e-12));
    ++i;
  }
}

// The fixture's parameters loaded into `net`, its batch through `net` in
// training mode, and the class-weighted cross-entropy of the logits (taken
// in double whatever T is).
template <class T>
LossAndGradient adf_cross_entropy(const Fixture& f, AdfNetTrain<T>& net) {
  read_tensors(f.file(), net.state_dict());
  net.set_training(true);
  const auto& es = f.shape("input.emg");
  const BatchLayout l = net.layout(int(es[0]), int(es[2]));
  const nn::Mat<T> logits = net.forward(fixture_batch<T>(f, "emg", l), fixture_batch<T>(f, "quat", l), l);
  const auto w = f.input("class_weight");
  return cross_entropy(logits.template cast<double>(), targets_of(f),
                       Eigen::Map<const Eigen::VectorXd>(w.data(), Eigen::Index(w.size())));
}

class TrainingStep : public ::testing::TestWithParam<std::string> {};

TEST_P(TrainingStep, AdfNetMatchesPyTorch) {
  const Fixture f("train_adf_" + GetParam());
  AdfNetTrain<double> net(models::AdfConfig::from_json(f.midhmi()["networks"]["adf"]), 7);
  const LossAndGradient ce = adf_cross_entropy(f, net);
  EXPECT_NEAR(ce.loss, f.file().values<double>("expected.loss")[0], 1e-11);
  net.zero_grad();
  net.backward(ce.grad);
  check_after_backward(f, net.state_dict());
}

TEST_P(TrainingStep, McfNetMatchesPyTorch) {
  const Fixture f("train_mcf_" + GetParam());
  McfNetTrain<double> net(models::McfConfig::from_json(f.midhmi()["networks"]["mcf.CG"], "mcf.CG"), 7);
  read_tensors(f.file(), net.state_dict("mcf.CG"));
  net.set_training(true);
  const auto& es = f.shape("input.emg");  // [S, L, Cs, T]
  const int S = int(es[0]), L = int(es[1]);
  const BatchLayout l = net.layout(S * L, int(es[3]));
  const nn::Mat<double> force = net.forward(fixture_batch<double>(f, "emg", l), fixture_batch<double>(f, "quat", l), l, S);
  const auto t = f.input("force");  // [S, L] row-major: window s L + l, the batch's order
  const Eigen::MatrixXd target = Eigen::Map<const Eigen::MatrixXd>(t.data(), 1, Eigen::Index(t.size()));
  const double scale = f.file().values<double>("mcf.CG.norm.force_scale")[0];
  const LossAndGradient mse = normalised_mse(force, target, scale);
  EXPECT_NEAR(mse.loss, f.file().values<double>("expected.loss")[0], 1e-11);
  net.zero_grad();
  net.backward(mse.grad);
  check_after_backward(f, net.state_dict("mcf.CG"));
}

INSTANTIATE_TEST_SUITE_P(Variants, TrainingStep, ::testing::Values("dual_att", "emg_only_noatt"));

TEST(TrainingStepMlp, StationarityMlpMatchesPyTorch) {
  const Fixture f("train_zupt_mlp");
  StationarityMlpTrain<double> net(7);
  read_tensors(f.file(), net.state_dict());
  const auto n = f.shape("input.imu")[0];
  const nn::Mat<double> logits = net.forward(Fixture::window<double>(f.input("imu"), 0, n, 36).transpose());
  const LossAndGradient ce = cross_entropy(logits, targets_of(f));
  EXPECT_NEAR(ce.loss, f.file().values<double>("expected.loss")[0], 1e-12);
  net.zero_grad();
  net.backward(ce.grad);
  check_after_backward(f, net.state_dict());
}

// The same step in float32 lands on PyTorch's float32 loss.
TEST(TrainingStepFloat, LossesMatchPyTorchFloat32) {
  const Fixture f("train_adf_dual_att");
  AdfNetTrain<float> net(models::AdfConfig::from_json(f.midhmi()["networks"]["adf"]), 7);
  const LossAndGradient ce = adf_cross_entropy(f, net);
  EXPECT_NEAR(ce.loss, f.file().values<double>("expected.f32.loss")[0], 1e-5);
}

}  // namespace
}  // namespace midhmi::train
