#pragma once
// A network's state in a safetensors file, as the model contract stores it:
// every parameter and buffer as F32 (whatever the training scalar), every
// num_batches_tracked as an I64 scalar, under the full state_dict names.
// BatchNorm is kept unfolded, so PyTorch's load_state_dict(strict=True)
// takes the tensors as they are and the inference classes fold it at load.
// A complete model file adds `__metadata__.midhmi` (models::ModelMetadata)
// to the same writer.
#include <span>

#include "midhmi/io/safetensors.hpp"
#include "midhmi/nn/train/parameters.hpp"
#include "midhmi/train/layers.hpp"

namespace midhmi::train {

template <class T>
void add_tensors(io::SafetensorsWriter& out, const StateDict<T>& state) {
  using Kind = typename StateDict<T>::Kind;
  for (const auto& e : state.entries()) {
    if (e.kind == Kind::counter) {
      const std::int64_t v = e.counter->value;
      out.add<std::int64_t>(e.name, {}, std::span<const std::int64_t>(&v, 1));
    } else {
      std::vector<float> v(std::size_t(e.tensor->value.size()));
      for (std::size_t i = 0; i < v.size(); ++i) v[i] = float(e.tensor->value[Eigen::Index(i)]);
      out.add<float>(e.name, e.tensor->shape, std::span<const float>(v));
    }
  }
}

/// Reads every entry of `state` from `file`, num_batches_tracked included;
/// InputError naming the file and the first tensor that is missing or
/// mis-shaped. Tensors of the file that `state` does not name are ignored
/// (a model file holds several networks).
template <class T>
void read_tensors(const io::SafetensorsFile& file, const StateDict<T>& state) {
  using Kind = typename StateDict<T>::Kind;
  for (const auto& e : state.entries()) {
    const io::TensorView* v = file.find(e.name);
    if (!v) throw InputError(file.source() + ": tensor '" + e.name + "' is missing");
    if (v->shape != e.shape()) throw InputError(file.source() + ": tensor '" + e.name + "' has the wrong shape");
    if (e.kind == Kind::counter) {
      e.counter->value = file.values<std::int64_t>(e.name)[0];
    } else {
      const auto x = file.values<double>(e.name);
      for (std::size_t i = 0; i < x.size(); ++i) e.tensor->value[Eigen::Index(i)] = T(x[i]);
    }
  }
}

}  // namespace midhmi::train
