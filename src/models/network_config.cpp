#include "midhmi/models/network_config.hpp"

#include <initializer_list>

namespace midhmi::models {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& network, const std::string& key, const std::string& what) {
  throw ConfigError("network '" + network + "': " + (key.empty() ? "" : "'" + key + "' ") + what);
}

int get_int(const json& j, const std::string& network, const char* key, int fallback, int min_value) {
  if (!j.contains(key)) return fallback;
  const json& v = j.at(key);
  if (!v.is_number_integer()) fail(network, key, "must be an integer");
  const auto x = v.get<long long>();
  if (x < min_value || x > 1'000'000) fail(network, key, "is out of range (" + std::to_string(x) + ")");
  return int(x);
}

bool get_bool(const json& j, const std::string& network, const char* key, bool fallback) {
  if (!j.contains(key)) return fallback;
  if (!j.at(key).is_boolean()) fail(network, key, "must be true or false");
  return j.at(key).get<bool>();
}

std::string get_string(const json& j, const std::string& network, const char* key, const std::string& fallback) {
  if (!j.contains(key)) return fallback;
  if (!j.at(key).is_string()) fail(network, key, "must be a string");
  return j.at(key).get<std::string>();
}

// The "fusion" key: the name (as to_string writes it) of one of `choices`.
template <class Fusion>
Fusion get_fusion(const json& j, const std::string& network, std::initializer_list<Fusion> choices) {
  const std::string f = get_string(j, network, "fusion", "dual");
  std::string names;
  for (const Fusion c : choices) {
    if (f == to_string(c)) return c;
    names += (names.empty() ? "" : ", ") + to_string(c);
  }
  fail(network, "fusion", "'" + f + "' is not one of " + names);
}

void check_odd(const std::string& network, const char* key, int k) {
  if (k % 2 == 0) fail(network, key, "must be odd so that windows keep their length (got " + std::to_string(k) + ")");
}

}  // namespace

AdfConfig AdfConfig::from_json(const json& j, const std::string& network) {
  if (!j.is_object()) fail(network, "", "config must be a JSON object");
  AdfConfig c;
  c.emg_channels = get_int(j, network, "emg_channels", c.emg_channels, 1);
  c.quat_channels = get_int(j, network, "quat_channels", c.quat_channels, 1);
  if (j.contains("classes")) {
    const json& cl = j.at("classes");
    if (!cl.is_array() || cl.empty()) fail(network, "classes", "must be a non-empty list of names");
    c.classes.clear();
    for (const auto& n : cl) {
      if (!n.is_string()) fail(network, "classes", "must hold strings");
      c.classes.push_back(n.get<std::string>());
    }
  }
  c.kernel = get_int(j, network, "kernel", c.kernel, 1);
  c.fe_blocks = get_int(j, network, "fe_blocks", c.fe_blocks, 1);
  c.attention = get_bool(j, network, "attention", c.attention);
  c.reduction = get_int(j, network, "reduction", c.reduction, 1);
  c.hidden = get_int(j, network, "hidden", c.hidden, 1);
  c.fusion = get_fusion(j, network, {AdfFusion::dual, AdfFusion::data, AdfFusion::feature, AdfFusion::emg_only});
  c.validate(network);
  return c;
}

void AdfConfig::validate(const std::string& network) const {
  check_odd(network, "kernel", kernel);
  if (quat_channels != 4) fail(network, "quat_channels", "must be 4 (one quaternion, w x y z)");
  if (classes.size() < 2) fail(network, "classes", "needs at least two classes");
}

json AdfConfig::to_json() const {
  return json{{"type", "adfnet"},       {"emg_channels", emg_channels}, {"quat_channels", quat_channels},
              {"classes", classes},     {"kernel", kernel},             {"fe_blocks", fe_blocks},
              {"attention", attention}, {"reduction", reduction},       {"hidden", hidden},
              {"fusion", to_string(fusion)}};
}

McfConfig McfConfig::from_json(const json& j, const std::string& network) {
  if (!j.is_object()) fail(network, "", "config must be a JSON object");
  McfConfig c;
  c.gesture = get_string(j, network, "gesture", c.gesture);
  c.emg_channels = get_int(j, network, "emg_channels", c.emg_channels, 1);
  c.quat_channels = get_int(j, network, "quat_channels", c.quat_channels, 1);
  c.kernel = get_int(j, network, "kernel", c.kernel, 1);
  c.fe_blocks = get_int(j, network, "fe_blocks", c.fe_blocks, 1);
  c.attention = get_bool(j, network, "attention", c.attention);
  c.temporal_kernel = get_int(j, network, "temporal_kernel", c.temporal_kernel, 1);
  c.lstm_hidden = get_int(j, network, "lstm_hidden", c.lstm_hidden, 1);
  c.fusion = get_fusion(j, network, {McfFusion::dual, McfFusion::emg_only});
  c.validate(network);
  return c;
}

void McfConfig::validate(const std::string& network) const {
  check_odd(network, "kernel", kernel);
  check_odd(network, "temporal_kernel", temporal_kernel);
  if (quat_channels != 4) fail(network, "quat_channels", "must be 4 (one quaternion, w x y z)");
}

json McfConfig::to_json() const {
  return json{{"type", "mcfnet"},         {"gesture", gesture},     {"emg_channels", emg_channels},
              {"quat_channels", quat_channels}, {"kernel", kernel}, {"fe_blocks", fe_blocks},
              {"attention", attention},   {"temporal_kernel", temporal_kernel}, {"lstm_hidden", lstm_hidden},
              {"fusion", to_string(fusion)}};
}

}  // namespace midhmi::models
