// The networks in training form, in eval mode, against the committed
// PyTorch fixtures (their parameters read into the training form) and
// against the inference classes loaded with the training form's export.
#include <gtest/gtest.h>

#include <random>

#include "fixture.hpp"
#include "midhmi/models/adfnet.hpp"
#include "midhmi/models/mcfnet.hpp"
#include "midhmi/models/stationarity_mlp.hpp"
#include "midhmi/train/adfnet.hpp"
#include "midhmi/train/export.hpp"
#include "midhmi/train/mcfnet.hpp"
#include "midhmi/train/stationarity_mlp.hpp"

namespace midhmi::train {
namespace {

using midhmi::test::Fixture;
using midhmi::test::matches_reference;

template <class T>
class TrainParity : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(TrainParity, Scalars);

/// The [N, C, T] (or [N, L, C, T]) fixture input `name` as a batch matrix.
template <class T>
Mat<T> fixture_batch(const Fixture& f, const std::string& name, const BatchLayout& l) {
  const auto& s = f.shape("input." + name);
  const auto x = f.input(name);
  const std::int64_t c = s[s.size() - 2], t = s.back();
  Mat<T> b = zero_batch<T>(c, l);
  for (int w = 0; w < l.n; ++w) put_window<T>(b, l, w, Fixture::window<T>(x, w, c, t));
  return b;
}

template <class T>
void check_adf_fixture(const std::string& name) {
  SCOPED_TRACE(name);
  const Fixture f(name);
  AdfNetTrain<T> net(models::AdfConfig::from_json(f.midhmi()["networks"]["adf"]), 1);
  read_tensors(f.file(), net.state_dict());
  net.set_training(false);
  const auto& es = f.shape("input.emg");
  const BatchLayout l = net.layout(int(es[0]), int(es[2]));
  const Mat<T> logits = net.forward(fixture_batch<T>(f, "emg", l), fixture_batch<T>(f, "quat", l), l);
  // logits is classes x N column-major: PyTorch's [N, classes] row-major.
  EXPECT_TRUE(matches_reference<T>(logits.transpose(), f.template expected<T>("logits")));
}

TYPED_TEST(TrainParity, AdfNetFixturesInEvalMode) {
  for (const char* fusion : {"dual", "data", "feature", "emg_only"})
    for (const char* att : {"att", "noatt"}) check_adf_fixture<TypeParam>(std::string("adf_") + fusion + "_" + att);
  check_adf_fixture<TypeParam>("adf_dual_att_64ch_T150");
}

TYPED_TEST(TrainParity, McfNetFixturesInEvalModeWithAndWithoutAnInitialState) {
  using T = TypeParam;
  for (const char* fusion : {"dual", "emg_only"})
    for (const char* att : {"att", "noatt"}) {
      const std::string name = std::string("mcf_") + fusion + "_" + att;
      SCOPED_TRACE(name);
      const Fixture f(name);
      McfNetTrain<T> net(models::McfConfig::from_json(f.midhmi()["networks"]["mcf.CG"], "mcf.CG"), 1);
      read_tensors(f.file(), net.state_dict());
      net.set_training(false);
      const auto& es = f.shape("input.emg");  // [N, L, Cs, T]
      const int S = int(es[0]), L = int(es[1]), H = int(f.shape("input.h0")[1]);
      const BatchLayout l = net.layout(S * L, int(es[3]));
      const Mat<T> emg = fixture_batch<T>(f, "emg", l), quat = fixture_batch<T>(f, "quat", l);
      const Mat<T> h0 = Fixture::window<T>(f.input("h0"), 0, S, H).transpose();
      const Mat<T> c0 = Fixture::window<T>(f.input("c0"), 0, S, H).transpose();
      const Mat<T> force = net.forward(emg, quat, l, S, h0, c0);
      EXPECT_TRUE(matches_reference<T>(force, f.template expected<T>("force")));
      EXPECT_TRUE(matches_reference<T>(Mat<T>(net.h_n().transpose()), f.template expected<T>("h_n")));
      EXPECT_TRUE(matches_reference<T>(Mat<T>(net.c_n().transpose()), f.template expected<T>("c_n")));
      const Mat<T> zero = net.forward(emg, quat, l, S);
      EXPECT_TRUE(matches_reference<T>(zero, f.template expected<T>("force_zero_state")));
    }
}

TYPED_TEST(TrainParity, StationarityMlpFixture) {
  using T = TypeParam;
  const Fixture f("zupt_mlp");
  StationarityMlpTrain<T> mlp(1);
  read_tensors(f.file(), mlp.state_dict());
  const auto n = f.shape("input.imu")[0];
  const Mat<T> x = Fixture::window<T>(f.input("imu"), 0, n, 36).transpose();
  EXPECT_TRUE(matches_reference<T>(Mat<T>(mlp.forward(x).transpose()), f.template expected<T>("logits")));
}

/// The tensors of a fixture that are the network's state (not input./expected.).
std::map<std::string, std::pair<io::Dtype, Shape>> fixture_state(const Fixture& f) {
  std::map<std::string, std::pair<io::Dtype, Shape>> out;
  for (const auto& t : f.file().tensors())
    if (t.name.rfind("input.", 0) != 0 && t.name.rfind("expected.", 0) != 0) out[t.name] = {t.dtype, t.shape};
  return out;
}

template <class Net>
void expect_export_matches_fixture(Net& net, const Fixture& f, const std::string& prefix) {
  io::SafetensorsWriter w;
  add_tensors(w, net.state_dict(prefix));
  const auto file = io::SafetensorsFile::parse(w.bytes(), "export");
  std::map<std::string, std::pair<io::Dtype, Shape>> got;
  for (const auto& t : file.tensors()) got[t.name] = {t.dtype, t.shape};
  // PyTorch wrote the fixture from state_dict(): the same names, dtypes and
  // shapes are what load_state_dict(strict=True) accepts.
  EXPECT_EQ(got, fixture_state(f));
}

TEST(TrainExport, TheStateDictIsPyTorchsForEveryVariant) {
  for (const char* fusion : {"dual", "data", "feature", "emg_only"})
    for (const char* att : {"att", "noatt"}) {
      const Fixture f(std::string("adf_") + fusion + "_" + att);
      AdfNetTrain<float> net(models::AdfConfig::from_json(f.midhmi()["networks"]["adf"]), 1);
      expect_export_matches_fixture(net, f, "adf");
    }
  for (const char* fusion : {"dual", "emg_only"})
    for (const char* att : {"att", "noatt"}) {
      const Fixture f(std::string("mcf_") + fusion + "_" + att);
      McfNetTrain<float> net(models::McfConfig::from_json(f.midhmi()["networks"]["mcf.CG"], "mcf.CG"), 1);
      expect_export_matches_fixture(net, f, "mcf.CG");
    }
  const Fixture f("zupt_mlp");
  StationarityMlpTrain<float> mlp(1);
  expect_export_matches_fixture(mlp, f, "zupt");
}

TEST(TrainExport, SpecsAreTheInferenceClassesDescriptions) {
  const models::AdfConfig ac;
  AdfNetTrain<float> adf(ac, 1);
  models::AdfNet<float> adf_inf(ac);
  auto key = [](const ParamSpecs& specs) {
    std::map<std::string, std::tuple<Shape, bool, bool>> m;
    for (const auto& s : specs) m[s.name] = {s.shape, s.integer, s.optional};
    return m;
  };
  EXPECT_EQ(key(adf.state_dict().specs()), key(adf_inf.describe("adf")));
  const models::McfConfig mc;
  McfNetTrain<float> mcf(mc, 1);
  EXPECT_EQ(key(mcf.state_dict().specs()), key(models::McfNet<float>(mc).describe("mcf.CG")));
  StationarityMlpTrain<float> mlp(1);
  EXPECT_EQ(key(mlp.state_dict().specs()), key(models::StationarityMlp<float>().describe("zupt")));
}

// Gives the BatchNorm layers non-trivial statistics and affine parameters:
// a few training forwards, then random weight and bias.
template <class Net>
void randomise_batchnorm(Net& net, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0.5f, 1.5f), v(-0.2f, 0.2f);
  const auto state = net.state_dict();  // entries() refers into it
  for (const auto& e : state.entries()) {
    const bool bn_weight = e.name.find(".bn") != std::string::npos && e.name.ends_with(".weight");
    const bool bn_bias = e.name.find(".bn") != std::string::npos && e.name.ends_with(".bias");
    if (bn_weight || bn_bias)
      for (Index i = 0; i < e.tensor->value.size(); ++i) e.tensor->value[i] = bn_weight ? u(rng) : v(rng);
  }
}

template <class T>
Mat<T> random_batch_of(Index rows, const BatchLayout& l, std::mt19937& rng, float lo, float hi) {
  std::uniform_real_distribution<float> u(lo, hi);
  Mat<T> m = zero_batch<T>(rows, l);
  for (int w = 0; w < l.n; ++w) window(m, l, w) = Mat<T>::NullaryExpr(rows, l.t, [&] { return T(u(rng)); });
  return m;
}

/// |a - b| <= 1e-5 max(1, |b|) elementwise.
::testing::AssertionResult close_in_float(const Mat<float>& a, const Mat<float>& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return ::testing::AssertionFailure() << "different sizes";
  for (Index i = 0; i < a.size(); ++i) {
    const float d = std::abs(a.data()[i] - b.data()[i]);
    if (!(d <= 1e-5f * std::max(1.f, std::abs(b.data()[i]))))
      return ::testing::AssertionFailure() << "element " << i << ": " << a.data()[i] << " vs " << b.data()[i];
  }
  return ::testing::AssertionSuccess();
}

TEST(TrainExport, AdfNetInEvalModeEqualsTheInferenceClassLoadedWithItsExport) {
  using F = models::AdfFusion;
  for (F fusion : {F::dual, F::data, F::feature, F::emg_only}) {
    SCOPED_TRACE(models::to_string(fusion));
    models::AdfConfig c;  // the contract's sizes: Cs 64, kernel 5, 2 blocks, hidden 128
    c.fusion = fusion;
    std::mt19937 rng(30);
    AdfNetTrain<float> net(c, 7);
    net.set_emg_range(Vec<float>::Constant(64, -1.f), Vec<float>::Constant(64, 2.f));
    const int T_ = 40;
    const BatchLayout l = net.layout(6, T_);
    const Mat<float> emg = random_batch_of<float>(64, l, rng, -1, 2), quat = random_batch_of<float>(4, l, rng, -1, 1);
    for (int step = 0; step < 3; ++step) net.forward(emg, quat, l);  // running statistics move
    randomise_batchnorm(net, rng);
    if (fusion == F::dual) net.fusion_weight().value << 0.8f, 0.3f;
    net.set_training(false);
    const Mat<float> logits = net.forward(emg, quat, l);

    models::AdfNet<float> inf(c);
    inf.load(StateSource<float>(net.state_dict()), "adf");
    inf.prepare(T_);
    for (int w = 0; w < l.n; ++w) {
      Vec<float> want(inf.classes());
      const Mat<float> e = window(emg, l, w), q = window(quat, l, w);
      inf.forward(e, q, want);
      EXPECT_TRUE(close_in_float(logits.col(w), want)) << "window " << w;
    }
  }
}

TEST(TrainExport, McfNetInEvalModeEqualsTheInferenceClassSteppedThroughEachSequence) {
  using F = models::McfFusion;
  for (F fusion : {F::dual, F::emg_only}) {
    SCOPED_TRACE(models::to_string(fusion));
    models::McfConfig c;
    c.fusion = fusion;
    std::mt19937 rng(31);
    McfNetTrain<float> net(c, 8);
    net.set_emg_range(Vec<float>::Constant(64, -1.f), Vec<float>::Constant(64, 2.f));
    net.set_force_scaling(12.5f, 1.5f);
    const int S = 2, L = 3, T_ = 30;
    const BatchLayout l = net.layout(S * L, T_);
    const Mat<float> emg = random_batch_of<float>(64, l, rng, -1, 2), quat = random_batch_of<float>(4, l, rng, -1, 1);
    for (int step = 0; step < 3; ++step) net.forward(emg, quat, l, S);
    randomise_batchnorm(net, rng);
    net.set_training(false);
    std::uniform_real_distribution<float> u(-0.5f, 0.5f);
    const Mat<float> h0 = Mat<float>::NullaryExpr(64, S, [&] { return u(rng); });
    const Mat<float> c0 = Mat<float>::NullaryExpr(64, S, [&] { return u(rng); });
    const Mat<float> force = net.forward(emg, quat, l, S, h0, c0);

    models::McfNet<float> inf(c);
    inf.load(StateSource<float>(net.state_dict()), "mcf.CG");
    inf.prepare(T_);
    for (int s = 0; s < S; ++s) {
      inf.set_state(h0.col(s), c0.col(s));
      Mat<float> want(1, L);
      for (int step = 0; step < L; ++step) {
        const int w = s * L + step;
        const Mat<float> e = window(emg, l, w), q = window(quat, l, w);
        want(0, step) = inf.step(e, q);
      }
      EXPECT_TRUE(close_in_float(force.middleCols(s * L, L), want)) << "sequence " << s;
      EXPECT_TRUE(close_in_float(net.h_n().col(s), inf.h()));
      EXPECT_TRUE(close_in_float(net.c_n().col(s), inf.c()));
    }
  }
}

TEST(TrainExport, StationarityMlpEqualsTheInferenceClass) {
  std::mt19937 rng(32);
  StationarityMlpTrain<float> mlp(9);
  std::uniform_real_distribution<float> u(-2.f, 2.f), s(0.5f, 3.f);
  const Vec<float> mean = Vec<float>::NullaryExpr(36, [&] { return u(rng); });
  const Vec<float> sd = Vec<float>::NullaryExpr(36, [&] { return s(rng); });
  mlp.set_standardisation(mean, sd);
  const Mat<float> x = Mat<float>::NullaryExpr(36, 10, [&] { return 3 * u(rng); });
  const Mat<float> logits = mlp.forward(x);
  models::StationarityMlp<float> inf;
  inf.load(StateSource<float>(mlp.state_dict()), "zupt");
  for (Index n = 0; n < x.cols(); ++n) {
    const Vec<float> xn = x.col(n);
    EXPECT_TRUE(close_in_float(logits.col(n), inf.logits(xn)));
  }
}

TEST(TrainExport, AModelFileWrittenFromTheTrainingFormLoadsStrictly) {
  models::AdfConfig ac;
  ac.emg_channels = 8;
  ac.hidden = 16;
  models::McfConfig mc;
  mc.emg_channels = 8;
  mc.lstm_hidden = 16;
  AdfNetTrain<float> adf(ac, 1);
  McfNetTrain<float> mcf(mc, 2);
  StationarityMlpTrain<float> mlp(3);
  // A training step's worth of counted batches, to see them survive.
  const BatchLayout l = adf.layout(2, 10);
  adf.forward(Mat<float>::Ones(8, l.cols()), Mat<float>::Ones(4, l.cols()), l);

  models::ModelMetadata meta;
  meta.networks["adf"] = ac.to_json();
  meta.networks["mcf.CG"] = mc.to_json();
  meta.networks["zupt"] = {{"type", "stationarity_mlp"}};
  io::SafetensorsWriter w;
  add_tensors(w, adf.state_dict());
  add_tensors(w, mcf.state_dict());
  add_tensors(w, mlp.state_dict());
  w.set_metadata("midhmi", meta.to_json_string());
  const auto file = io::SafetensorsFile::parse(w.bytes(), "trained.safetensors");
  const auto model = models::Model<float>::from_file(file);  // strict: every tensor checked
  EXPECT_EQ(file.values<std::int64_t>("adf.fe_data.blocks.0.bn1.num_batches_tracked")[0], 1);

  // And back into a fresh training form, counters included.
  AdfNetTrain<float> again(ac, 99);
  read_tensors(file, again.state_dict());
  const auto a = adf.state_dict(), b = again.state_dict();
  for (std::size_t i = 0; i < a.entries().size(); ++i) {
    const auto &x = a.entries()[i], &y = b.entries()[i];
    if (x.counter)
      EXPECT_EQ(x.counter->value, y.counter->value) << x.name;
    else
      EXPECT_EQ((x.tensor->value - y.tensor->value).cwiseAbs().maxCoeff(), 0.f) << x.name;
  }
}

}  // namespace
}  // namespace midhmi::train
