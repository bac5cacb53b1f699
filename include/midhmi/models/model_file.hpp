#pragma once
// The midhmi model file (docs/model-file.md, the model contract): one
// safetensors file holding one or more networks under the prefixes `adf`,
// `mcf.<gesture>` and `zupt`, and in `__metadata__.midhmi` their configs,
// the sEMG preprocessing, the window, the calibration and the wrist form.
//
// Loading checks every tensor against the configs before any value is
// read, and names the first tensor that is missing, mis-shaped or of the
// wrong dtype, then the first unexpected one, with the file.
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "midhmi/geometry/frames.hpp"
#include "midhmi/io/safetensors.hpp"
#include "midhmi/models/adfnet.hpp"
#include "midhmi/models/mcfnet.hpp"
#include "midhmi/models/stationarity_mlp.hpp"

namespace midhmi::models {

/// The sEMG window the networks were trained on: length and step in samples at rate_hz.
struct WindowSpec {
  double rate_hz = 2000.0;  ///< sEMG rate the window is counted in
  int length = 150;         ///< samples (75 ms at 2 kHz)
  int step = 75;            ///< samples (37.5 ms)
};

/// The model file's `__metadata__.midhmi`: configs, preprocessing, window, calibration, wrist form.
struct ModelMetadata {
  int format = 1;  ///< version of the model contract
  nlohmann::json networks = nlohmann::json::object();       ///< prefix -> config (with "type")
  nlohmann::json preprocessing = nlohmann::json::object();  ///< causal sEMG filters, in order; {} = none
  WindowSpec window;  ///< window length and step
  Quatd q_offset;                                           ///< calibration.q_offset (identity when absent)
  WristForm wrist = WristForm::relative;  ///< how the wrist quaternion is formed from the two IMUs
  nlohmann::json extra = nlohmann::json::object();          ///< any other keys (training provenance, ...), kept

  /// Parses `__metadata__.midhmi`; InputError naming `source` and the key.
  static ModelMetadata parse(const std::string& text, const std::string& source);
  /// The metadata as JSON text, as written into a model file.
  std::string to_json_string() const;
};

/// Checks a file's tensors against `specs` (see the header comment).
void check_tensors(const io::SafetensorsFile& file, const nn::ParamSpecs& specs);

/// Tensor values of a checked file, for the layers' load().
class FileParams final : public nn::ParamSource {
 public:
  /// Reads from `file`, which must outlive this object.
  explicit FileParams(const io::SafetensorsFile& file) : file_(file) {}
  std::vector<double> values(const std::string& name) const override { return file_.values<double>(name); }

 private:
  const io::SafetensorsFile& file_;
};

/// The networks of a model file, ready to run.
template <class T = float>
class Model {
 public:
  /// Reads and checks a model file; InputError naming the file and the first bad tensor or key.
  static Model load(const std::filesystem::path& path) { return from_file(io::SafetensorsFile::read(path)); }

  /// Builds every network the metadata names and loads it; InputError naming `file` and the problem.
  static Model from_file(const io::SafetensorsFile& file) {
    Model m;
    m.source_ = file.source();
    const auto it = file.metadata().find("midhmi");
    if (it == file.metadata().end())
      throw InputError(file.source() + ": no __metadata__ key 'midhmi': not a midhmi model file");
    m.meta_ = ModelMetadata::parse(it->second, file.source());
    nn::ParamSpecs specs;
    for (const auto& [prefix, config] : m.meta_.networks.items()) {
      const std::string type = config.at("type").template get<std::string>();  // checked by parse()
      try {
        if (type == "adfnet") {
          m.adf_ = std::make_unique<AdfNet<T>>(AdfConfig::from_json(config, prefix));
          append(specs, m.adf_->describe(prefix));
        } else if (type == "mcfnet") {
          auto net = std::make_unique<McfNet<T>>(McfConfig::from_json(config, prefix));
          append(specs, net->describe(prefix));
          m.mcf_.emplace(net->config().gesture, std::move(net));
        } else {
          m.zupt_ = std::make_unique<StationarityMlp<T>>();
          append(specs, m.zupt_->describe(prefix));
        }
      } catch (const ConfigError& e) {
        throw InputError(file.source() + ": " + e.what());
      }
    }
    check_tensors(file, specs);
    const FileParams params(file);
    if (m.adf_) m.adf_->load(params, "adf");
    for (auto& [gesture, net] : m.mcf_) net->load(params, "mcf." + gesture);
    if (m.zupt_) m.zupt_->load(params, "zupt");
    return m;
  }

  const std::string& source() const noexcept { return source_; }  ///< the file it was read from
  const ModelMetadata& metadata() const noexcept { return meta_; }  ///< its `__metadata__.midhmi`

  /// The gesture network, or nullptr when the file has none.
  AdfNet<T>* adf() noexcept { return adf_.get(); }
  /// The force network of a grasp gesture, or nullptr.
  McfNet<T>* mcf(const std::string& gesture) noexcept {
    auto it = mcf_.find(gesture);
    return it == mcf_.end() ? nullptr : it->second.get();
  }
  /// The gestures that have a force network, in name order.
  std::vector<std::string> mcf_gestures() const {
    std::vector<std::string> g;
    for (const auto& [name, net] : mcf_) g.push_back(name);
    return g;
  }
  /// The stationarity MLP, or nullptr when the file has none (or it was taken).
  StationarityMlp<T>* zupt() noexcept { return zupt_.get(); }
  /// Moves the stationarity MLP out, e.g. into a HandPoseEstimator.
  std::unique_ptr<StationarityMlp<T>> take_zupt() noexcept { return std::move(zupt_); }

 private:
  static void append(nn::ParamSpecs& to, nn::ParamSpecs from) {
    for (auto& s : from) to.push_back(std::move(s));
  }

  std::string source_;
  ModelMetadata meta_;
  std::unique_ptr<AdfNet<T>> adf_;
  std::map<std::string, std::unique_ptr<McfNet<T>>> mcf_;
  std::unique_ptr<StationarityMlp<T>> zupt_;
};

}  // namespace midhmi::models
