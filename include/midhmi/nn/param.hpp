#pragma once
// How layers name their parameters and read them at load time, without
// knowing the file format: a layer describes the tensors it needs
// (PyTorch state_dict names and shapes) and reads their values, in
// PyTorch's memory order, from a ParamSource. models/ checks a file against
// the descriptions before any value is read.
#include <cstdint>
#include <string>
#include <vector>

namespace midhmi::nn {

/// One tensor a layer reads: its name, shape and dtype kind, and why the shape is what it is.
struct ParamSpec {
  std::string name;                 ///< full name, e.g. "adf.fe_data.blocks.0.conv1.weight"
  std::vector<std::int64_t> shape;  ///< PyTorch shape
  bool integer = false;             ///< an I64 buffer (num_batches_tracked)
  bool optional = false;            ///< accepted when present, not required (num_batches_tracked)
  std::string why;                  ///< where the shape comes from, for error messages ("kernel 5")
};

using ParamSpecs = std::vector<ParamSpec>;  ///< the tensors a network reads, in the order described

/// Where layers read their parameters from (a checked model file), without knowing its format.
class ParamSource {
 public:
  virtual ~ParamSource() = default;
  /// The values of a described, validated tensor in row-major (PyTorch) order.
  virtual std::vector<double> values(const std::string& name) const = 0;
};

}  // namespace midhmi::nn
