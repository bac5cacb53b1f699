// ADF-Net (every fusion, attention on and off), MCF-Net (dual and emg_only,
// attention on and off, state carried across windows) and the stationarity
// MLP against PyTorch, in float and double.
#include <gtest/gtest.h>

#include "fixture.hpp"
#include "midhmi/models/adfnet.hpp"
#include "midhmi/models/mcfnet.hpp"
#include "midhmi/models/stationarity_mlp.hpp"

namespace midhmi::models {
namespace {

using nn::Mat;
using nn::Vec;
using test::Fixture;
using test::matches_reference;

template <class T>
class NetworkParity : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(NetworkParity, Scalars);

template <class T>
void check_adf(const std::string& name) {
  SCOPED_TRACE(name);
  const Fixture f(name);
  AdfNet<T> net(AdfConfig::from_json(f.midhmi()["networks"]["adf"]));
  net.load(f.params(), "adf");
  const auto& es = f.shape("input.emg");  // [N, Cs, T]
  const auto& qs = f.shape("input.quat");
  net.prepare(int(es[2]));
  const auto emg = f.input("emg"), quat = f.input("quat");
  const auto want = f.template expected<T>("logits");
  for (std::int64_t n = 0; n < es[0]; ++n) {
    Vec<T> logits(net.classes());
    net.forward(Fixture::window<T>(emg, n, es[1], es[2]), Fixture::window<T>(quat, n, qs[1], qs[2]), logits);
    EXPECT_TRUE(matches_reference<T>(logits, want, std::size_t(n * net.classes()))) << "window " << n;
  }
}

TYPED_TEST(NetworkParity, AdfNetEveryFusionWithAndWithoutAttention) {
  for (const char* fusion : {"dual", "data", "feature", "emg_only"})
    for (const char* att : {"att", "noatt"}) check_adf<TypeParam>(std::string("adf_") + fusion + "_" + att);
}

TYPED_TEST(NetworkParity, AdfNetFullSize64Channels) { check_adf<TypeParam>("adf_dual_att_64ch_T150"); }

template <class T>
void check_mcf(const std::string& name) {
  SCOPED_TRACE(name);
  const Fixture f(name);
  McfNet<T> net(McfConfig::from_json(f.midhmi()["networks"]["mcf.CG"], "mcf.CG"));
  net.load(f.params(), "mcf.CG");
  const auto& es = f.shape("input.emg");  // [N, L, Cs, T]
  const std::int64_t N = es[0], L = es[1], Cs = es[2], T_ = es[3], H = f.shape("input.h0")[1];
  net.prepare(int(T_));
  const auto emg = f.input("emg"), quat = f.input("quat"), h0 = f.input("h0"), c0 = f.input("c0");
  const auto force = f.template expected<T>("force"), zero = f.template expected<T>("force_zero_state");
  const auto h_n = f.template expected<T>("h_n"), c_n = f.template expected<T>("c_n");
  for (std::int64_t n = 0; n < N; ++n) {
    // With the fixture's initial state, the state carried window to window.
    net.set_state(Fixture::window<T>(h0, n, H, 1), Fixture::window<T>(c0, n, H, 1));
    Vec<T> got(L);
    for (std::int64_t l = 0; l < L; ++l)
      got[l] = net.step(Fixture::window<T>(emg, n * L + l, Cs, T_), Fixture::window<T>(quat, n * L + l, 4, T_));
    EXPECT_TRUE(matches_reference<T>(got, force, std::size_t(n * L))) << "sequence " << n;
    EXPECT_TRUE(matches_reference<T>(net.h(), h_n, std::size_t(n * H)));
    EXPECT_TRUE(matches_reference<T>(net.c(), c_n, std::size_t(n * H)));
    // From a zero state, as `midhmi infer` runs each sequence.
    net.reset_state();
    for (std::int64_t l = 0; l < L; ++l)
      got[l] = net.step(Fixture::window<T>(emg, n * L + l, Cs, T_), Fixture::window<T>(quat, n * L + l, 4, T_));
    EXPECT_TRUE(matches_reference<T>(got, zero, std::size_t(n * L))) << "sequence " << n << " from zero state";
  }
}

TYPED_TEST(NetworkParity, McfNetDualAndEmgOnlyWithAndWithoutAttention) {
  for (const char* fusion : {"dual", "emg_only"})
    for (const char* att : {"att", "noatt"}) check_mcf<TypeParam>(std::string("mcf_") + fusion + "_" + att);
}

TYPED_TEST(NetworkParity, StationarityMlp) {
  using T = TypeParam;
  const Fixture f("zupt_mlp");
  StationarityMlp<T> mlp;
  mlp.load(f.params(), "zupt");
  const auto x = f.input("imu");
  const auto want = f.template expected<T>("logits");
  for (std::int64_t n = 0; n < f.shape("input.imu")[0]; ++n) {
    const Vec<T> in = Fixture::window<T>(x, n, 36, 1);
    EXPECT_TRUE(matches_reference<T>(mlp.logits(in), want, std::size_t(n * 2))) << "sample " << n;
  }
}

TEST(StationarityMlpDetector, ReadsTheNewestSixSamplesNewestFirst) {
  // The detector's input order is the contract's: [a(t), w(t), a(t-1), w(t-1), ...].
  const Fixture f("zupt_mlp");
  StationarityMlp<double> mlp;
  mlp.load(f.params(), "zupt");
  const auto x = f.input("imu");
  const auto want = f.expected<double>("logits");
  for (std::int64_t n = 0; n < 5; ++n) {
    ImuHistory h(16);
    for (int k = 5; k >= 0; --k) {  // oldest first, so that sample k ends up k steps back
      ImuSample s;
      for (int i = 0; i < 3; ++i) {
        s.acc[i] = x[std::size_t(n * 36 + 6 * k + i)];
        s.gyro[i] = x[std::size_t(n * 36 + 6 * k + 3 + i)];
      }
      h.push_back(s);
    }
    EXPECT_EQ(mlp.is_stationary(h), want[std::size_t(2 * n + 1)] > want[std::size_t(2 * n)]) << "sample " << n;
  }
  EXPECT_EQ(mlp.window_samples(), 6u);
  EXPECT_EQ(mlp.name(), "mlp");
}

}  // namespace
}  // namespace midhmi::models
