#pragma once
// PyTorch's default initialisation, in distribution (its random stream
// cannot be matched, only what it draws from):
//   Conv1d, Linear: weight ~ kaiming_uniform(a = sqrt 5) = U(-1/sqrt(fan_in), 1/sqrt(fan_in)),
//                   bias   ~ U(-1/sqrt(fan_in), 1/sqrt(fan_in)), fan_in = in * k (in for Linear)
//   LSTM:           every tensor ~ U(-1/sqrt(H), 1/sqrt(H))
//   BatchNorm1d:    weight 1, bias 0, running_mean 0, running_var 1
#include <cmath>

#include "midhmi/nn/train/parameters.hpp"
#include "midhmi/core/random.hpp"

namespace midhmi::nn::train {

/// kaiming_uniform with a = sqrt(5): gain sqrt(2 / (1 + a^2)) = sqrt(1/3),
/// bound gain * sqrt(3 / fan_in) = 1 / sqrt(fan_in).
inline double default_bound(std::int64_t fan_in) noexcept { return fan_in > 0 ? 1.0 / std::sqrt(double(fan_in)) : 0.0; }

template <class T>
void fill_uniform(Param<T>& p, double bound, Rng& rng) noexcept {
  for (Eigen::Index i = 0; i < p.value.size(); ++i) p.value[i] = T(rng.symmetric(bound));
}

}  // namespace midhmi::nn::train
