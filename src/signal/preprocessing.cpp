#include "midhmi/signal/preprocessing.hpp"

#include <algorithm>
#include <cmath>

#include "midhmi/core/error.hpp"
#include "midhmi/signal/filter_design.hpp"

namespace midhmi::signal {
namespace {

using nlohmann::json;

double number(const json& f, const std::string& where, const char* key, double fallback) {
  if (!f.contains(key)) return fallback;
  if (!f.at(key).is_number()) throw ConfigError(where + ": '" + key + "' must be a number");
  return f.at(key).get<double>();
}

Sos design(const FilterSpec& f, double fs) {
  if (f.type == "bandpass") return butterworth_bandpass(f.order, f.low_hz, f.high_hz, fs);
  if (f.type == "highpass") return butterworth_highpass(f.order, f.cutoff_hz, fs);
  if (f.type == "lowpass") return butterworth_lowpass(f.order, f.cutoff_hz, fs);
  if (f.type == "notch") return notch(f.freq_hz, f.q, fs);
  throw ConfigError("unknown filter type '" + f.type + "' (expected bandpass, highpass, lowpass or notch)");
}

}  // namespace

Preprocessing::Preprocessing(double rate_hz, std::vector<FilterSpec> filters) : rate_hz_(rate_hz), filters_(std::move(filters)) {
  for (std::size_t i = 0; i < filters_.size(); ++i) {
    try {
      for (const auto& s : design(filters_[i], rate_hz_).sections) sos_.sections.push_back(s);
    } catch (const ConfigError& e) {
      throw ConfigError("preprocessing filter " + std::to_string(i) + " (" + filters_[i].type + "): " + e.what());
    }
  }
}

Preprocessing Preprocessing::standard(double rate_hz, double mains_hz) {
  std::vector<FilterSpec> f;
  FilterSpec band;
  band.type = "bandpass";
  band.order = 4;
  band.low_hz = 20.0;
  band.high_hz = std::min(450.0, 0.45 * rate_hz);  // below Nyquist at low rates (MYO: 200 Hz -> 90 Hz)
  if (band.high_hz <= band.low_hz) {
    band.type = "highpass";
    band.cutoff_hz = std::min(20.0, 0.2 * rate_hz);
  }
  f.push_back(band);
  if (mains_hz > 0 && mains_hz < rate_hz / 2) {
    FilterSpec n;
    n.type = "notch";
    n.freq_hz = mains_hz;
    n.q = 30.0;
    f.push_back(n);
  }
  return Preprocessing(rate_hz, f);
}

Preprocessing Preprocessing::from_json(const json& j) {
  if (j.is_null() || (j.is_object() && j.empty())) return Preprocessing();
  if (!j.is_object()) throw ConfigError("preprocessing must be a JSON object");
  if (!j.contains("filters") || !j.at("filters").is_array()) throw ConfigError("preprocessing: 'filters' must be a list");
  if (j.at("filters").empty()) return Preprocessing();
  if (!j.contains("rate_hz")) throw ConfigError("preprocessing: 'rate_hz' is required (filters depend on the sampling rate)");
  const double rate = number(j, "preprocessing", "rate_hz", 0.0);
  std::vector<FilterSpec> filters;
  for (std::size_t i = 0; i < j.at("filters").size(); ++i) {
    const json& f = j.at("filters")[i];
    const std::string where = "preprocessing filter " + std::to_string(i);
    if (!f.is_object() || !f.contains("type") || !f.at("type").is_string()) throw ConfigError(where + ": needs a 'type'");
    FilterSpec s;
    s.type = f.at("type").get<std::string>();
    if (f.contains("order")) {
      if (!f.at("order").is_number_integer()) throw ConfigError(where + ": 'order' must be an integer");
      s.order = f.at("order").get<int>();
    }
    s.low_hz = number(f, where, "low_hz", s.low_hz);
    s.high_hz = number(f, where, "high_hz", s.high_hz);
    s.cutoff_hz = number(f, where, "cutoff_hz", s.cutoff_hz);
    s.freq_hz = number(f, where, "freq_hz", s.freq_hz);
    s.q = number(f, where, "q", s.q);
    filters.push_back(s);
  }
  return Preprocessing(rate, filters);
}

int Preprocessing::settling_samples(double tolerance) const {
  if (filters_.empty()) return 0;
  // The impulse response over up to 30 s; the last sample above the
  // tolerance ends the settling.
  SosFilter<double> f(sos_, 1);
  const int n = int(std::min(30.0 * rate_hz_, 1e7));
  Eigen::Matrix<double, 1, 1> x;
  std::vector<double> h(std::size_t(std::max(n, 1)));
  double peak = 0;
  for (int k = 0; k < n; ++k) {
    x[0] = k == 0 ? 1.0 : 0.0;
    f.process(x);
    h[std::size_t(k)] = std::abs(x[0]);
    peak = std::max(peak, h[std::size_t(k)]);
  }
  int last = 0;
  for (int k = 0; k < n; ++k)
    if (h[std::size_t(k)] > tolerance * peak) last = k;
  return last + 1;
}

json Preprocessing::to_json() const {
  if (filters_.empty()) return json::object();
  json list = json::array();
  for (const auto& f : filters_) {
    json e = {{"type", f.type}};
    if (f.type == "bandpass") e.update({{"order", f.order}, {"low_hz", f.low_hz}, {"high_hz", f.high_hz}});
    else if (f.type == "notch") e.update({{"freq_hz", f.freq_hz}, {"q", f.q}});
    else e.update({{"order", f.order}, {"cutoff_hz", f.cutoff_hz}});
    list.push_back(e);
  }
  return {{"rate_hz", rate_hz_}, {"filters", list}};
}

}  // namespace midhmi::signal
