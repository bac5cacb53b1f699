#include "midhmi/train/parent_adaptation.hpp"

#include "midhmi/core/error.hpp"
#include "midhmi/core/number_format.hpp"

namespace midhmi::train {

AdaptationRequest::Tensors adaptation_tensors(std::string_view name) {
  if (name == "all") return AdaptationRequest::Tensors::all;
  if (name == "head") return AdaptationRequest::Tensors::head;
  if (name == "slow") return AdaptationRequest::Tensors::slow;
  throw ConfigError("unknown adaptation '" + std::string(name) + "' (known: all, head, slow)");
}

const std::vector<std::string>& parent_fixed_options() {
  static const std::vector<std::string> names = {"fusion", "no-attention", "force-fusion", "kernel", "fe-blocks", "hidden",
                                                 "lstm-hidden", "window", "step", "wrist", "preprocessing", "mains",
                                                 "norm-percentiles"};
  return names;
}

namespace {

// An asked-for setting that differs from the parent's is refused by name.
void refuse_conflicts(const TrainConfig& asked, const TrainConfig& parent, const std::set<std::string>& given,
                      const OptionSpelling& spell, const std::string& file) {
  const auto has = [&](const char* o) { return given.count(o) > 0; };
  const auto refuse = [&](const char* option, const std::string& mine, const std::string& theirs) {
    if (mine != theirs)
      throw ConfigError(spell(option) + " " + mine + " conflicts with " + file + ": the parent model has " + theirs +
                        " (the architecture, preprocessing and window come from the parent)");
  };
  const auto num = [](double x) { return format_number(x); };
  if (has("fusion")) refuse("fusion", models::to_string(asked.fusion), models::to_string(parent.fusion));
  if (has("no-attention") && !asked.attention && parent.attention) refuse("no-attention", "(no attention)", "attention");
  if (has("force-fusion") && parent.force_fusion)
    refuse("force-fusion", models::to_string(asked.mcf_fusion()), models::to_string(*parent.force_fusion));
  if (has("kernel")) refuse("kernel", std::to_string(asked.kernel), std::to_string(parent.kernel));
  if (has("fe-blocks")) refuse("fe-blocks", std::to_string(asked.fe_blocks), std::to_string(parent.fe_blocks));
  if (has("hidden")) refuse("hidden", std::to_string(asked.hidden), std::to_string(parent.hidden));
  if (has("lstm-hidden") && parent.force_fusion) refuse("lstm-hidden", std::to_string(asked.lstm_hidden), std::to_string(parent.lstm_hidden));
  if (has("window")) refuse("window", num(asked.timing.length_s), num(parent.timing.length_s));
  if (has("step")) refuse("step", num(asked.timing.step_s), num(parent.timing.step_s));
  if (has("wrist")) refuse("wrist", std::string(to_string(asked.wrist)), std::string(to_string(parent.wrist)));
  for (const char* o : {"preprocessing", "mains"})
    if (has(o)) throw ConfigError(spell(o) + " conflicts with " + file + ": the preprocessing comes from the parent model");
}

}  // namespace

void adapt_from_parent(TrainConfig& c, ParentModel parent, const AdaptationRequest& r, const std::set<std::string>& asked,
                       const OptionSpelling& spell, const std::string& file) {
  const TrainConfig inherited = inherit_from_parent(c, parent);
  refuse_conflicts(c, inherited, asked, spell, file);
  if (!(r.feature_lr_scale > 0 && r.feature_lr_scale <= 1)) throw ConfigError(spell("feature-lr-scale") + " must lie in (0, 1]");
  if (!asked.count("norm-percentiles")) {  // the parent's recorded method, unless another is asked for
    c.norm_low_quantile = inherited.norm_low_quantile;
    c.norm_high_quantile = inherited.norm_high_quantile;
  }
  const double scale = r.tensors == AdaptationRequest::Tensors::all    ? 1.0
                       : r.tensors == AdaptationRequest::Tensors::head ? 0.0
                                                                       : r.feature_lr_scale;
  c.adf.feature_lr_scale = c.mcf.feature_lr_scale = scale;
  c.init = InitOptions{std::move(parent), r.keep_normalisation, r.align_electrodes};
}

}  // namespace midhmi::train
