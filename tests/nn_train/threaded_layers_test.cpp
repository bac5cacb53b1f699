// The layers that split their work across threads (convolution and
// BatchNorm inside a ResBlock, Linear, LSTM): threaded against serial in
// double, equal to rounding, and bit-identical across runs at a given
// thread count.
#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "midhmi/core/random.hpp"
#include "midhmi/core/thread_pool.hpp"
#include "midhmi/nn/train/linear.hpp"
#include "midhmi/nn/train/lstm.hpp"
#include "midhmi/nn/train/resblock.hpp"
#include "seeded_batch.hpp"

namespace midhmi::nn::train {
namespace {

using test::seeded_batch;

TEST(ThreadedLayers, EqualSerialOnesToRounding) {
  ThreadPool two(2);
  const BatchLayout l = BatchLayout::make(9, 61, 2);  // 585 columns, 9 windows: uneven halves
  const Mat<double> x = seeded_batch<double>(5, l, 7), dy = seeded_batch<double>(5, l, 8);
  auto run_block = [&](ThreadPool& pool) {
    ResBlock<double> block(5, 5);
    Rng init(3);
    block.init(init);
    StateDict<double> s;
    block.state("", s);
    std::vector<double> v;
    const Mat<double> y = block.forward(x, l, pool);
    const Mat<double> dx = block.backward(dy, pool);
    v.insert(v.end(), y.data(), y.data() + y.size());
    v.insert(v.end(), dx.data(), dx.data() + dx.size());
    for (auto* p : s.parameters()) v.insert(v.end(), p->grad.data(), p->grad.data() + p->grad.size());
    for (const auto& e : s.entries())
      if (e.kind == StateDict<double>::Kind::buffer)
        v.insert(v.end(), e.tensor->value.data(), e.tensor->value.data() + e.tensor->value.size());
    return v;
  };
  auto run_linear_lstm = [&](ThreadPool& pool) {
    Linear<double> fc(6, 4);
    Lstm<double> lstm(4, 3);
    Rng init(4);
    fc.init(init);
    lstm.init(init);
    StateDict<double> s;
    fc.state("fc", s);
    lstm.state("lstm", s);
    const Mat<double> in = Mat<double>::NullaryExpr(6, 600, [](Index i) { return std::sin(0.37 * double(i)); });
    const Mat<double> h = lstm.forward(fc.forward(in, pool), 100, pool);
    const Mat<double> dh = Mat<double>::NullaryExpr(3, 600, [](Index i) { return std::cos(0.11 * double(i)); });
    const Mat<double> dx = fc.backward(lstm.backward(dh, pool), pool);
    std::vector<double> v(h.data(), h.data() + h.size());
    v.insert(v.end(), dx.data(), dx.data() + dx.size());
    for (auto* p : s.parameters()) v.insert(v.end(), p->grad.data(), p->grad.data() + p->grad.size());
    return v;
  };
  for (auto run : {std::function<std::vector<double>(ThreadPool&)>(run_block),
                   std::function<std::vector<double>(ThreadPool&)>(run_linear_lstm)}) {
    const auto a = run(serial_pool()), b = run(two);
    ASSERT_EQ(a.size(), b.size());
    double worst = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      worst = std::max(worst, std::abs(a[i] - b[i]) / std::max(1.0, std::abs(a[i])));
    EXPECT_LT(worst, 1e-12);
    EXPECT_EQ(run(two), b);
  }
}

}  // namespace
}  // namespace midhmi::nn::train
