#pragma once
// A batch matrix of uniform random values on [-1, 1) from a seed, for the
// tests that compare runs: the values are drawn in float, so that the float
// and double forms of a batch from one seed hold the same numbers.
#include <cstdint>
#include <random>

#include "midhmi/nn/train/batch.hpp"

namespace midhmi::nn::train::test {

/// Random values in the windows of the batch, zero padding.
template <class T>
Mat<T> seeded_batch(Index rows, const BatchLayout& l, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  Mat<T> m = zero_batch<T>(rows, l);
  for (int w = 0; w < l.n; ++w) window(m, l, w) = Mat<T>::NullaryExpr(rows, l.t, [&] { return T(u(rng)); });
  return m;
}

}  // namespace midhmi::nn::train::test
