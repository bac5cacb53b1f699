// The training-form layers' forward passes against the PyTorch layer
// fixtures (tests/fixtures), their tensors read through the state names:
// Conv1d with odd and even kernels, BatchNorm and the blocks in eval mode,
// the LSTM from a given state.
#include <gtest/gtest.h>

#include "fixture.hpp"
#include "midhmi/nn/train/channel_attention.hpp"
#include "midhmi/train/export.hpp"
#include "midhmi/nn/train/feature_extractor.hpp"
#include "midhmi/nn/train/linear.hpp"
#include "midhmi/nn/train/lstm.hpp"
#include "midhmi/nn/train/temporal_attention.hpp"

namespace midhmi::nn::train {
namespace {

using midhmi::test::Fixture;
using midhmi::test::matches_reference;
using midhmi::train::read_tensors;

template <class T>
class TrainLayerParity : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(TrainLayerParity, Scalars);

// The fixture's tensors read into `layer` through its state names.
template <class T, class Layer>
void read_state(const Fixture& f, Layer& layer) {
  StateDict<T> s;
  layer.state("", s);
  read_tensors(f.file(), s);
}

// Runs layer.forward(batch of input.x, layout) and compares every output window with expected.y.
template <class T, class Layer>
void check_windows(const Fixture& f, int pad, Layer& layer) {
  const auto& xs = f.shape("input.x");  // [N, C, T]
  const auto x = f.input("x");
  const BatchLayout l = BatchLayout::make(int(xs[0]), int(xs[2]), pad);
  Mat<T> b = zero_batch<T>(xs[1], l);
  for (int w = 0; w < l.n; ++w) put_window<T>(b, l, w, Fixture::window<T>(x, w, xs[1], xs[2]));
  const auto& ys = f.template expected_shape<T>("y");
  const Mat<T> y = layer.forward(b, l, serial_pool());
  const BatchLayout lo = l.with_length(int(ys[2]));
  const auto want = f.template expected<T>("y");
  for (int w = 0; w < l.n; ++w)
    EXPECT_TRUE(matches_reference<T>(Mat<T>(window(y, lo, w)), want, std::size_t(w * ys[1] * ys[2]))) << "window " << w;
}

TYPED_TEST(TrainLayerParity, Conv1dOddAndEvenKernels) {
  using T = TypeParam;
  for (const char* name :
       {"conv1d_4_8_k3_T15", "conv1d_8_4_k4_T15", "conv1d_8_8_k7_T15", "conv1d_68_68_k4_T1", "conv1d_4_4_k5_T1"}) {
    SCOPED_TRACE(name);
    const Fixture f(name);
    const auto& ws = f.shape("weight");
    Conv1d<T> conv{int(ws[1]), int(ws[0]), int(ws[2])};
    read_state<T>(f, conv);
    check_windows<T>(f, conv.padding(), conv);
  }
}

TYPED_TEST(TrainLayerParity, BatchNormAndBlocksInEvalMode) {
  using T = TypeParam;
  for (const char* name : {"batchnorm1d_8_T15", "batchnorm1d_68_T15"}) {
    SCOPED_TRACE(name);
    const Fixture f(name);
    BatchNorm1d<T> bn(int(f.shape("weight")[0]));
    read_state<T>(f, bn);
    bn.set_training(false);
    check_windows<T>(f, 0, bn);
  }
  for (const char* name : {"resblock_8_k5_T15", "resblock_4_k3_T1"}) {
    SCOPED_TRACE(name);
    const Fixture f(name);
    const auto& ws = f.shape("conv1.weight");
    ResBlock<T> block{int(ws[0]), int(ws[2])};
    read_state<T>(f, block);
    block.set_training(false);
    check_windows<T>(f, block.padding(), block);
  }
  {
    const Fixture f("fe_8_k5_b2_T15");
    FeatureExtractor<T> fe(8, 5, 2);
    read_state<T>(f, fe);
    fe.set_training(false);
    check_windows<T>(f, 2, fe);
  }
}

TYPED_TEST(TrainLayerParity, AttentionModules) {
  using T = TypeParam;
  for (const char* name : {"channel_attention_8_r4_T15", "channel_attention_4_r4_T1"}) {
    SCOPED_TRACE(name);
    const Fixture f(name);
    ChannelAttention<T> att(int(f.shape("enc.weight")[1]), 4);
    read_state<T>(f, att);
    check_windows<T>(f, 0, att);
  }
  for (const char* name : {"temporal_attention_k7_C8_T15", "temporal_attention_k3_C4_T1"}) {
    SCOPED_TRACE(name);
    const Fixture f(name);
    TemporalAttention<T> att(int(f.shape("conv.weight")[2]));
    read_state<T>(f, att);
    check_windows<T>(f, att.padding(), att);
  }
}

TYPED_TEST(TrainLayerParity, LinearAndLstm) {
  using T = TypeParam;
  {
    const Fixture f("linear_68_128");
    Linear<T> fc(68, 128);
    read_state<T>(f, fc);
    const auto n = f.shape("input.x")[0];
    const Mat<T> x = Fixture::window<T>(f.input("x"), 0, n, 68).transpose();
    EXPECT_TRUE(matches_reference<T>(Mat<T>(fc.forward(x, serial_pool()).transpose()), f.template expected<T>("y")));
  }
  for (const char* name : {"lstm_8_16_L5", "lstm_68_64_L3"}) {
    SCOPED_TRACE(name);
    const Fixture f(name);
    const auto& xs = f.shape("input.x");  // [N, L, C]
    const int S = int(xs[0]), L = int(xs[1]), C = int(xs[2]), H = int(f.shape("input.h0")[1]);
    Lstm<T> lstm(C, H);
    read_state<T>(f, lstm);
    const Mat<T> x = Fixture::window<T>(f.input("x"), 0, Index(S) * L, C).transpose();  // sequence-major columns
    const Mat<T> h0 = Fixture::window<T>(f.input("h0"), 0, S, H).transpose();
    const Mat<T> c0 = Fixture::window<T>(f.input("c0"), 0, S, H).transpose();
    const Mat<T> h = lstm.forward(x, S, h0, c0, serial_pool());
    EXPECT_TRUE(matches_reference<T>(Mat<T>(h.transpose()), f.template expected<T>("h_seq")));
    EXPECT_TRUE(matches_reference<T>(Mat<T>(lstm.h_n().transpose()), f.template expected<T>("h_n")));
    EXPECT_TRUE(matches_reference<T>(Mat<T>(lstm.c_n().transpose()), f.template expected<T>("c_n")));
  }
}

}  // namespace
}  // namespace midhmi::nn::train
