#pragma once
// The networks' configurations, as the model contract's JSON
// (`__metadata__.midhmi.networks.<prefix>`). Keys absent from a file take
// the contract's defaults; present keys of the wrong type or value are a
// ConfigError naming the network and the key.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "midhmi/core/error.hpp"

namespace midhmi::models {

/// How ADF-Net fuses sEMG and quaternion: both ways (the paper's), early, late, or sEMG alone.
enum class AdfFusion { dual, data, feature, emg_only };
/// How MCF-Net fuses: sEMG and quaternion branches, or sEMG alone.
enum class McfFusion { dual, emg_only };

/// "dual", "data", "feature", "emg_only", as in a model file.
inline std::string to_string(AdfFusion f) {
  switch (f) {
    case AdfFusion::dual: return "dual";
    case AdfFusion::data: return "data";
    case AdfFusion::feature: return "feature";
    case AdfFusion::emg_only: return "emg_only";
  }
  return "?";
}
/// "dual" or "emg_only", as in a model file.
inline std::string to_string(McfFusion f) { return f == McfFusion::dual ? "dual" : "emg_only"; }

/// The eight gestures of MI-DHMI: rest and seven grasps.
inline const std::vector<std::string>& default_gesture_names() {
  static const std::vector<std::string> names = {"Re", "CG", "SG", "LG", "HG", "PP", "TP", "LP"};
  return names;
}

/// ADF-Net's configuration (`networks.adf` of a model file); defaults are the contract's.
struct AdfConfig {
  int emg_channels = 64;  ///< sEMG channels
  int quat_channels = 4;  ///< quaternion components (4)
  std::vector<std::string> classes = default_gesture_names();  ///< class names, in the logits' order
  int kernel = 5;  ///< convolution kernel, samples
  int fe_blocks = 2;  ///< residual blocks per feature extractor
  bool attention = true;  ///< channel attention after the extractors
  int reduction = 4;  ///< channel attention's reduction ratio
  int hidden = 128;  ///< units of the hidden fully connected layer
  AdfFusion fusion = AdfFusion::dual;  ///< how the two inputs are fused

  /// Channels after fusion.
  int fused_channels() const noexcept { return fusion == AdfFusion::emg_only ? emg_channels : emg_channels + quat_channels; }
  /// From a model file's JSON; absent keys take the defaults; ConfigError naming `network` and the key.
  static AdfConfig from_json(const nlohmann::json& j, const std::string& network = "adf");
  /// The JSON a model file stores.
  nlohmann::json to_json() const;
  /// ConfigError naming `network` and the first value out of range.
  void validate(const std::string& network = "adf") const;
};

/// MCF-Net's configuration (`networks.mcf.<gesture>` of a model file); defaults are the contract's.
struct McfConfig {
  std::string gesture = "CG";  ///< the grasp gesture it estimates the force of
  int emg_channels = 64;  ///< sEMG channels
  int quat_channels = 4;  ///< quaternion components (4)
  int kernel = 5;  ///< convolution kernel, samples
  int fe_blocks = 2;  ///< residual blocks per feature extractor
  bool attention = true;  ///< temporal attention after the extractors
  int temporal_kernel = 7;  ///< temporal attention's kernel, samples
  int lstm_hidden = 64;  ///< LSTM hidden units
  McfFusion fusion = McfFusion::dual;  ///< how the two inputs are fused

  /// Channels after fusion.
  int fused_channels() const noexcept { return fusion == McfFusion::emg_only ? emg_channels : emg_channels + quat_channels; }
  /// From a model file's JSON; absent keys take the defaults; ConfigError naming `network` and the key.
  static McfConfig from_json(const nlohmann::json& j, const std::string& network = "mcf");
  /// The JSON a model file stores.
  nlohmann::json to_json() const;
  /// ConfigError naming `network` and the first value out of range.
  void validate(const std::string& network = "mcf") const;
};

}  // namespace midhmi::models
