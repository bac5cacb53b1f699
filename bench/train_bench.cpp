// Training throughput, one optimiser step on a batch (forward, loss,
// backward, gradient clipping, Adam), in windows per second: ADF-Net dual
// with attention at the contract's sizes (Cs 64, Ci 4, T 150, kernel 5, two
// blocks, hidden 128), batch 32, and MCF-Net dual with attention on 4
// sequences of 8 windows; 1 and 2 threads. bench/torch_compare.py --training
// runs the same steps in PyTorch on the CPU.
#include <benchmark/benchmark.h>

#include <random>

#include "midhmi/train/adfnet.hpp"
#include "midhmi/train/mcfnet.hpp"
#include "midhmi/train/losses.hpp"
#include "midhmi/train/optimizer.hpp"

namespace {

using namespace midhmi;
using namespace midhmi::nn::train;
using midhmi::train::AdfNetTrain;
using midhmi::train::McfNetTrain;
using midhmi::nn::Mat;
using midhmi::nn::Vec;


Mat<float> random_batch(Index rows, const BatchLayout& l, unsigned seed, float scale) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.f, scale);
  Mat<float> m = zero_batch<float>(rows, l);
  for (int w = 0; w < l.n; ++w) window(m, l, w) = Mat<float>::NullaryExpr(rows, l.t, [&] { return n(rng); });
  return m;
}

template <class Net>
train::Adam<float> adam_for(Net& net, std::vector<std::pair<float*, Eigen::Index>>& grads) {
  train::Adam<float> adam;
  for (auto* p : net.state_dict().parameters()) {
    adam.add(p->value.data(), p->grad.data(), p->value.size());
    grads.push_back({p->grad.data(), p->grad.size()});
  }
  return adam;
}

void BM_AdfNetDualTrainStep(benchmark::State& state) {
  const int threads = int(state.range(0)), batch = 32;
  const models::AdfConfig c;
  ThreadPool pool(threads);
  AdfNetTrain<float> net(c, 1, 0.0);
  net.set_thread_pool(pool);
  net.set_emg_range(Vec<float>::Constant(64, -300.f), Vec<float>::Constant(64, 300.f));
  const BatchLayout l = net.layout(batch, 150);
  const Mat<float> emg = random_batch(64, l, 1, 50.f), quat = random_batch(4, l, 2, 0.5f);
  std::vector<int> targets(batch);
  for (int i = 0; i < batch; ++i) targets[std::size_t(i)] = i % 8;
  std::vector<std::pair<float*, Eigen::Index>> grads;
  auto adam = adam_for(net, grads);
  for (auto _ : state) {
    net.zero_grad();
    const auto logits = net.forward(emg, quat, l);
    const auto ce = train::cross_entropy(logits.cast<double>(), targets);
    net.backward(ce.grad.cast<float>());
    train::clip_grad_norm<float>(grads, 1.0);
    adam.step();
    benchmark::DoNotOptimize(ce.loss);
  }
  state.SetItemsProcessed(state.iterations() * batch);
  state.counters["windows/s"] = benchmark::Counter(double(state.iterations()) * batch, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_AdfNetDualTrainStep)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_McfNetDualTrainStep(benchmark::State& state) {
  const int threads = int(state.range(0)), sequences = 4, length = 8;
  const models::McfConfig c;
  ThreadPool pool(threads);
  McfNetTrain<float> net(c, 1);
  net.set_thread_pool(pool);
  net.set_emg_range(Vec<float>::Constant(64, -300.f), Vec<float>::Constant(64, 300.f));
  const BatchLayout l = net.layout(sequences * length, 150);
  const Mat<float> emg = random_batch(64, l, 1, 50.f), quat = random_batch(4, l, 2, 0.5f);
  const Eigen::MatrixXd target = Eigen::MatrixXd::Constant(1, sequences * length, 5.0);
  std::vector<std::pair<float*, Eigen::Index>> grads;
  auto adam = adam_for(net, grads);
  for (auto _ : state) {
    net.zero_grad();
    const Eigen::MatrixXd force = net.forward(emg, quat, l, sequences).cast<double>();
    const auto mse = train::normalised_mse(force, target, 1.0);
    net.backward(mse.grad.cast<float>());
    train::clip_grad_norm<float>(grads, 1.0);
    adam.step();
    benchmark::DoNotOptimize(mse.loss);
  }
  state.SetItemsProcessed(state.iterations() * sequences * length);
  state.counters["windows/s"] =
      benchmark::Counter(double(state.iterations()) * sequences * length, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_McfNetDualTrainStep)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
