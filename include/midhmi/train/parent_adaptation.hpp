#pragma once
// Adapting a trained model to new recordings (`midhmi train --init PARENT`,
// `midhmi eval-transfer --parent`, Python `train(init=...)`): the parent
// fixes the architecture, the preprocessing, the window and the wrist form
// (inherit_from_parent); a caller's explicit setting that disagrees is
// refused by name, not silently replaced; the request says which tensors
// move and how fast.
#include <functional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "midhmi/train/train_model.hpp"

namespace midhmi::train {

/// Which tensors adapting a parent moves, and how.
struct AdaptationRequest {
  enum class Tensors { all, head, slow };
  /// all: every tensor at the learning rate; head: the feature extractors
  /// frozen; slow: the feature extractors at feature_lr_scale of the rate.
  Tensors tensors = Tensors::all;
  double feature_lr_scale = 0.1;  ///< with `slow`, in (0, 1]
  bool keep_normalisation = false;
  bool align_electrodes = true;
};

/// "all", "head", "slow"; ConfigError naming the known ones.
AdaptationRequest::Tensors adaptation_tensors(std::string_view name);

/// The options a parent fixes, as the command line names them ("fusion",
/// "fe-blocks", ...; "norm-percentiles" is not refused: asked for, it
/// replaces the parent's recorded method).
const std::vector<std::string>& parent_fixed_options();

/// How a caller spells an option in its messages ("--fe-blocks" on the
/// command line, "fe_blocks" in Python).
using OptionSpelling = std::function<std::string(const std::string& option)>;

/// `config` set to adapt `parent` (`file` names it in messages): what the
/// parent fixes (inherit_from_parent), each option of `asked` (the caller's
/// explicit settings, by their command-line names) that disagrees refused
/// with a ConfigError that spells it; the normalisation method the parent
/// recorded unless `asked` has "norm-percentiles"; the request's learning
/// rates and InitOptions. ConfigError for a feature_lr_scale outside (0, 1].
void adapt_from_parent(TrainConfig& config, ParentModel parent, const AdaptationRequest& request,
                       const std::set<std::string>& asked, const OptionSpelling& spell, const std::string& file);

}  // namespace midhmi::train
