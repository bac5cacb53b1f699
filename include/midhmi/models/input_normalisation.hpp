#pragma once
// What the networks do to their raw inputs (model contract): sEMG is
// min-max normalised per channel with the model's buffers,
// s' = (s - min) / (max - min); quaternions are made sign-canonical (w >= 0)
// per time step.
#include "midhmi/nn/param.hpp"
#include "midhmi/nn/tensor.hpp"

namespace midhmi::models {

/// The sEMG min-max normalisation of the model contract, per channel, with the model file's buffers.
template <class T>
class EmgMinMax {
 public:
  EmgMinMax() = default;
  /// Identity normalisation (min 0, range 1) until load().
  explicit EmgMinMax(int channels) : min_(nn::Vec<T>::Zero(channels)), range_(nn::Vec<T>::Ones(channels)) {}

  /// Appends the two buffers (emg_min, emg_max; one value per channel) under `prefix`.
  void describe(const std::string& prefix, nn::ParamSpecs& out) const {
    out.push_back({nn::join(prefix, "emg_min"), {min_.size()}, false, false, "emg_channels"});
    out.push_back({nn::join(prefix, "emg_max"), {min_.size()}, false, false, "emg_channels"});
  }
  /// Reads emg_min and emg_max under `prefix`.
  void load(const std::string& prefix, const nn::ParamSource& src) {
    const auto lo = src.values(nn::join(prefix, "emg_min"));
    const auto hi = src.values(nn::join(prefix, "emg_max"));
    for (Eigen::Index c = 0; c < min_.size(); ++c) {
      min_[c] = T(lo[c]);
      range_[c] = T(hi[c]) - T(lo[c]);  // in T, as PyTorch computes max - min
    }
  }
  /// out = (s - min) / (max - min), channel by channel (a division, not a
  /// multiplication by the reciprocal, to round as PyTorch does).
  void apply(nn::In<T> s, nn::Out<T> out) const noexcept {
    out.leftCols(s.cols()).array() = (s.colwise() - min_).array().colwise() / range_.array();
  }

 private:
  nn::Vec<T> min_, range_;
};

/// q: 4 x T, w first; columns with w < 0 are negated.
template <class T>
void canonicalise_quaternions(nn::In<T> q, nn::Out<T> out) noexcept {
  for (Eigen::Index t = 0; t < q.cols(); ++t) out.col(t) = (q(0, t) < T(0) ? T(-1) : T(1)) * q.col(t);
}

}  // namespace midhmi::models
