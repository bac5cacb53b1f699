#pragma once
// The networks' input transforms on the batch layout, as the inference
// classes apply them (models/input_normalisation.hpp): min-max sEMG
// normalisation with the buffers emg_min, emg_max, and sign-canonical
// quaternions (w >= 0). Both act on the raw inputs, which need no
// gradient; only the windows are written, so the padding of a raw batch
// may hold anything.
#include "midhmi/nn/train/batch.hpp"
#include "midhmi/nn/train/parameters.hpp"
#include "midhmi/train/layers.hpp"

namespace midhmi::train {

template <class T>
class EmgMinMax {
 public:
  explicit EmgMinMax(int channels) : min_("emg_min", {channels}, false), max_("emg_max", {channels}, false) {
    max_.value.setOnes();
  }

  void state(const std::string& prefix, StateDict<T>& out) {
    out.add(prefix, min_);
    out.add(prefix, max_);
  }
  Param<T>& emg_min() noexcept { return min_; }
  Param<T>& emg_max() noexcept { return max_; }
  void set_range(VecIn<T> lo, VecIn<T> hi) {
    if (lo.size() != min_.value.size() || hi.size() != max_.value.size())
      throw ConfigError("emg range: expected " + std::to_string(min_.value.size()) + " channels");
    min_.value = lo;
    max_.value = hi;
  }

  /// out = (s - min) / (max - min) on the windows, zero on the padding
  /// (a division, as PyTorch, not a product with the reciprocal).
  void apply(In<T> s, const BatchLayout& l, Out<T> out) const {
    check_batch<T>(s, min_.value.size(), l, "sEMG batch");
    const Vec<T> range = max_.value - min_.value;
    zero_padding<T>(out, l);
    for (int w = 0; w < l.n; ++w)
      window(out, l, w) = ((window(s, l, w).colwise() - min_.value).array().colwise() / range.array()).matrix();
  }

 private:
  Param<T> min_, max_;
};

/// q: 4 x cols raw quaternions (w first); out: the same with every column
/// of w < 0 negated on the windows, zero on the padding.
template <class T>
void canonicalise_quaternions(In<T> q, const BatchLayout& l, Out<T> out) {
  check_batch<T>(q, 4, l, "quaternion batch");
  zero_padding<T>(out, l);
  for (int w = 0; w < l.n; ++w)
    for (Index c = l.first(w); c < l.first(w) + l.t; ++c) out.col(c) = (q(0, c) < T(0) ? T(-1) : T(1)) * q.col(c);
}

}  // namespace midhmi::train
