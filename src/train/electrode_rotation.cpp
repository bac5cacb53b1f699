#include "midhmi/train/electrode_rotation.hpp"

#include <algorithm>

#include "midhmi/core/error.hpp"

namespace midhmi::train {
namespace {

bool starts_with(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }
bool ends_with(const std::string& s, const std::string& p) { return s.size() >= p.size() && s.compare(s.size() - p.size(), p.size(), p) == 0; }

// new[..., i, ...] = old[..., perm[i], ...] along each of `axes` of a row-major tensor.
void permute_axes(Param<float>& t, const std::vector<int>& axes, const std::vector<int>& perm) {
  for (const int axis : axes) {
    const std::int64_t n = t.shape[std::size_t(axis)];
    if (n != std::int64_t(perm.size()))
      throw ConfigError("permute_emg_channels: axis " + std::to_string(axis) + " of '" + t.name + "' has " + std::to_string(n) +
                        " entries, the permutation " + std::to_string(perm.size()));
    std::int64_t outer = 1, inner = 1;
    for (int d = 0; d < axis; ++d) outer *= t.shape[std::size_t(d)];
    for (std::size_t d = std::size_t(axis) + 1; d < t.shape.size(); ++d) inner *= t.shape[d];
    const Vec<float> old = t.value;
    for (std::int64_t o = 0; o < outer; ++o)
      for (std::int64_t i = 0; i < n; ++i)
        for (std::int64_t k = 0; k < inner; ++k)
          t.value[Index((o * n + i) * inner + k)] = old[Index((o * n + perm[std::size_t(i)]) * inner + k)];
  }
}

}  // namespace

std::vector<int> ring_rotation(const RingLayout& rings, int steps) {
  std::vector<int> perm(std::size_t(rings.rows * rings.columns));
  const int n = rings.columns;
  for (int r = 0; r < rings.rows; ++r)
    for (int j = 0; j < n; ++j) perm[std::size_t(r * n + j)] = r * n + ((j + steps) % n + n) % n;
  return perm;
}

void permute_emg_channels(const StateDict<float>& state, const std::string& prefix, int cs, const std::vector<int>& perm) {
  if (int(perm.size()) != cs) throw ConfigError("permute_emg_channels: a permutation of " + std::to_string(perm.size()) + " for " + std::to_string(cs) + " channels");
  std::vector<int> fused = perm;  // Cs + 4: the quaternion channels stay
  for (int q = 0; q < 4; ++q) fused.push_back(cs + q);
  for (const auto& e : state.entries()) {
    if (!e.tensor || !starts_with(e.name, prefix + ".")) continue;
    const std::string n = e.name.substr(prefix.size() + 1);
    Param<float>& t = *e.tensor;
    // The channel space of this tensor: sEMG alone, or sEMG and quaternion.
    const bool emg_space = starts_with(n, "fe_emg.") || starts_with(n, "att_emg.") || starts_with(n, "norm.emg_");
    const bool fused_space = starts_with(n, "fe_data.") || starts_with(n, "att_data.") || starts_with(n, "att_feat.");
    const std::int64_t channels_of_fc = t.shape.size() == 2 ? t.shape[1] : 0;
    if (emg_space || fused_space) {
      const std::vector<int>& p = emg_space ? perm : fused;
      if (starts_with(n, "att_")) {
        if (ends_with(n, "enc.weight")) permute_axes(t, {1}, p);
        else if (ends_with(n, "dec.weight") || ends_with(n, "dec.bias")) permute_axes(t, {0}, p);
      } else if (t.shape.size() == 3) {
        permute_axes(t, {0, 1}, p);  // a convolution [out, in, k] inside the channel space
      } else if (t.shape.size() == 1) {
        permute_axes(t, {0}, p);     // its biases, BatchNorm parameters and statistics, the normalisation
      }
    } else if (n == "fc1.weight") {
      permute_axes(t, {1}, channels_of_fc == cs ? perm : fused);
    } else if (starts_with(n, "fuse1.") || starts_with(n, "fuse2.")) {
      const std::int64_t c = t.shape[0];
      const std::vector<int>& p = c == cs ? perm : fused;
      if (t.shape.size() == 3) permute_axes(t, {0, 1}, p);
      else permute_axes(t, {0}, p);
    } else if (n == "lstm.weight_ih_l0") {
      permute_axes(t, {1}, channels_of_fc == cs ? perm : fused);
    }
  }
}

}  // namespace midhmi::train
