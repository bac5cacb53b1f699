#include "midhmi/eval/online_evaluation.hpp"

#include <cmath>
#include <cstdio>

#include "midhmi/core/error.hpp"
#include "midhmi/core/rest_class.hpp"
#include "midhmi/core/number_format.hpp"
#include "midhmi/eval/session_calibration.hpp"
#include "midhmi/models/model_file.hpp"
#include "midhmi/online/recording_player.hpp"
#include "midhmi/train/statistics_adaptation.hpp"

namespace midhmi::eval {
namespace {

// The figures of one session's metrics, by name; absent when the session
// has nothing to score them on (no force sensor, no pose).
std::map<std::string, double> figures_of(const DecodeMetrics& m) {
  std::map<std::string, double> f;
  if (m.labelled_windows > 0) {
    f["CA_argmax"] = m.ca_raw;
    f["CA"] = m.ca_debounced;
  }
  long attempts = 0, successes = 0;
  for (const auto& [name, g] : m.grasp_success) {
    attempts += g.attempts;
    successes += g.successes;
  }
  if (attempts > 0) f["grasp_success"] = double(successes) / double(attempts);
  if (m.grip_all.windows > 1) {
    f["grip_R2"] = m.grip_all.r2;
    f["grip_RMSE_N"] = m.grip_all.rmse;
    f["estimate_R2"] = m.force_all.r2;
    f["estimate_RMSE_N"] = m.force_all.rmse;
  }
  if (m.grip_session.windows > 1) f["grip_session_R2"] = m.grip_session.r2;
  if (m.held_s > 0) {
    f["grip_changes_per_s"] = m.grip_changes_per_s;
    f["grip_jerk_rms"] = m.grip_jerk_rms;
    f["target_jerk_rms"] = m.target_jerk_rms;
  }
  if (m.pose_samples > 0) {
    f["hand_rmse_m"] = m.position_rmse_m;
    f["target_rmse_m"] = m.target_rmse_m;
    f["hand_drift_m_per_min"] = m.position_drift_m_per_min;
    f["target_drift_m_per_min"] = m.target_drift_m_per_min;
  }
  return f;
}


}  // namespace

const std::vector<std::string>& online_figure_names() {
  static const std::vector<std::string> names = {
      "CA_argmax",          "CA",           "grasp_success", "grip_R2",         "grip_RMSE_N",   "estimate_R2",
      "estimate_RMSE_N",    "grip_session_R2", "grip_changes_per_s", "grip_jerk_rms", "target_jerk_rms", "hand_rmse_m",
      "target_rmse_m",      "hand_drift_m_per_min", "target_drift_m_per_min"};
  return names;
}

OnlineEvaluation evaluate_online(const std::filesystem::path& model, const OnlineEvaluationOptions& o,
                                 const std::function<void(int, int)>& progress) {
  if (o.variants.empty()) throw ConfigError("the online evaluation needs at least one way of decoding");
  if (o.people < 1 || o.seeds.empty()) throw ConfigError("the online evaluation needs at least one person and one seed");
  OnlineEvaluation e;
  e.description = std::to_string(o.people * int(o.seeds.size())) + " unseen simulated people (S" + std::to_string(o.first_subject) +
                  "-S" + std::to_string(o.first_subject + o.people - 1) + ", seeds";
  for (std::size_t k = 0; k < o.seeds.size(); ++k) e.description += (k ? ", " : " ") + std::to_string(o.seeds[k]);
  e.description += "; " + std::to_string(o.simulation.plan.repetitions) + " x " + format_number(o.simulation.plan.grasp_s) + " s grasps";
  if (o.adapt_statistics) e.description += "; each adapted without labels on a second session";
  e.description += ")";
  // Read once: the parent of every adaptation, or the file decoded as it is.
  const std::optional<train::ParentModel> parent =
      o.adapt_statistics ? std::optional<train::ParentModel>(train::ParentModel::read(model)) : std::nullopt;
  const io::SafetensorsFile shipped = parent ? parent->file : io::SafetensorsFile::read(model);
  (void)models::Model<float>::from_file(shipped);  // fails here, before any simulation, when the file cannot be read
  const int total = int(o.seeds.size()) * o.people * int(o.variants.size());
  int done = 0;
  for (std::uint64_t seed : o.seeds) {
    for (int p = 0; p < o.people; ++p) {
      sim::SimulationOptions so = o.simulation;
      so.seed = seed;
      const int subject = o.first_subject + p;
      const io::Recording r = sim::simulate_session(so, sim::study_subject(seed, subject), 1);
      const std::optional<Quatd> q_offset = o.calibration_s > 0 ? session_q_offset(r, o.calibration_s) : std::nullopt;
      io::SafetensorsFile file = shipped;
      if (parent) {
        train::RecordingSet second;
        second.recordings.push_back(sim::simulate_session(so, sim::study_subject(seed, subject), 2));
        second.sources.push_back("S" + std::to_string(subject) + "_session2 (seed " + std::to_string(seed) + ")");
        file = io::SafetensorsFile::parse(train::adapt_statistics(*parent, second).file.bytes(), "adapted " + model.filename().string());
      }
      for (const auto& v : o.variants) {
        DecoderOptions options = v.options;
        if (q_offset && !options.q_offset) options.q_offset = q_offset;
        options.hand_pose = r.hand_imu && r.hand_imu->size() > 0;
        Decoder d(models::Model<float>::from_file(file), options);
        std::vector<DecodedWindow> kept;
        online::play_recording(d, r, [&](const DecoderOutput& out) { kept.push_back(DecodedWindow::of(out)); }, "simulated session");
        const double window_s = d.window_length() / d.emg_rate_hz();
        e.classes = d.class_names();
        e.sessions.push_back({seed, subject, v.name, decode_metrics(r, kept, d.class_names(), window_s)});
        if (progress) progress(++done, total);
      }
    }
  }
  for (const auto& v : o.variants) {
    VariantSummary s;
    s.variant = v.name;
    std::map<std::string, std::vector<double>> values, grip, estimate;
    for (const auto& sc : e.sessions) {
      if (sc.variant != v.name) continue;
      for (const auto& [k, x] : figures_of(sc.metrics)) values[k].push_back(x);
      for (const auto& [g, out] : sc.metrics.grasp_success) {
        s.grasp_success[g].first += out.successes;
        s.grasp_success[g].second += out.attempts;
      }
      for (const auto& [g, fit] : sc.metrics.grip)
        if (fit.windows > 1) grip[g].push_back(fit.r2);
      for (const auto& [g, fit] : sc.metrics.force)
        if (fit.windows > 1) estimate[g].push_back(fit.r2);
    }
    for (const auto& [k, x] : values) s.figures[k] = mean_sd(x);
    for (const auto& [g, x] : grip) s.grip_r2[g] = mean_sd(x);
    for (const auto& [g, x] : estimate) s.estimate_r2[g] = mean_sd(x);
    e.summaries.push_back(std::move(s));
  }
  return e;
}

nlohmann::json OnlineEvaluation::to_json() const {
  const auto spread_json = [](const Spread& s) { return nlohmann::json{{"mean", s.mean}, {"sd", s.sd}, {"n", s.n}}; };
  nlohmann::json j = {{"description", description}, {"classes", classes}, {"variants", nlohmann::json::array()},
                      {"sessions", nlohmann::json::array()}};
  for (const auto& s : summaries) {
    nlohmann::json v = {{"name", s.variant}};
    for (const auto& [k, x] : s.figures) v["figures"][k] = spread_json(x);
    for (const auto& [g, x] : s.grasp_success) v["grasp_success"][g] = {{"successes", x.first}, {"attempts", x.second}};
    for (const auto& [g, x] : s.grip_r2) v["grip_R2"][g] = spread_json(x);
    for (const auto& [g, x] : s.estimate_r2) v["estimate_R2"][g] = spread_json(x);
    j["variants"].push_back(v);
  }
  for (const auto& sc : sessions) j["sessions"].push_back({{"seed", sc.seed}, {"subject", sc.subject}, {"variant", sc.variant}, {"metrics", sc.metrics.to_json()}});
  return j;
}

OnlineEvaluation OnlineEvaluation::summaries_from_json(const nlohmann::json& j, const std::string& source) {
  OnlineEvaluation e;
  try {
    e.classes = j.at("classes").get<std::vector<std::string>>();
    e.description = j.value("description", std::string());
    const auto spread = [](const nlohmann::json& x) { return Spread{x.at("mean").get<double>(), x.at("sd").get<double>(), x.at("n").get<long>()}; };
    for (const auto& v : j.at("variants")) {
      VariantSummary s;
      s.variant = v.at("name").get<std::string>();
      // Each map is optional (a variant without force has no grip_R2).
      const auto each = [&v](const char* key, const auto& f) {
        if (const auto it = v.find(key); it != v.end())
          for (auto m = it->begin(); m != it->end(); ++m) f(m.key(), m.value());
      };
      each("figures", [&](const std::string& k, const nlohmann::json& x) { s.figures[k] = spread(x); });
      each("grasp_success", [&](const std::string& g, const nlohmann::json& x) {
        s.grasp_success[g] = {x.at("successes").get<long>(), x.at("attempts").get<long>()};
      });
      each("grip_R2", [&](const std::string& g, const nlohmann::json& x) { s.grip_r2[g] = spread(x); });
      each("estimate_R2", [&](const std::string& g, const nlohmann::json& x) { s.estimate_r2[g] = spread(x); });
      e.summaries.push_back(std::move(s));
    }
  } catch (const nlohmann::json::exception& ex) {
    throw InputError(source + ": not an eval-online summary (" + ex.what() + ")");
  }
  return e;
}

std::string OnlineEvaluation::markdown() const {
  std::string md;
  const auto row = [&](const std::string& name, const std::function<std::string(const VariantSummary&)>& cell) {
    md += "| " + name;
    for (const auto& s : summaries) md += " | " + cell(s);
    md += " |\n";
  };
  md += "| figure";
  for (const auto& s : summaries) md += " | " + s.variant;
  md += " |\n|---";
  for (std::size_t i = 0; i < summaries.size(); ++i) md += "|---:";
  md += "|\n";
  const auto fig = [](const std::string& k, double scale, int decimals) {
    return [k, scale, decimals](const VariantSummary& s) {
      const auto it = s.figures.find(k);
      return it == s.figures.end() ? std::string("-") : it->second.text(decimals, scale);
    };
  };
  row("gesture CA, arg-max (%)", fig("CA_argmax", 100, 1));
  row("gesture CA, debounced (%)", fig("CA", 100, 1));
  row("grasp success, per session (%)", fig("grasp_success", 100, 1));
  for (const auto& c : classes) {
    if (is_rest_class(c)) continue;
    row("grasp success " + c, [&](const VariantSummary& s) {
      const auto it = s.grasp_success.find(c);
      if (it == s.grasp_success.end()) return std::string("-");
      char b[48];
      std::snprintf(b, sizeof b, "%ld / %ld", it->second.first, it->second.second);
      return std::string(b);
    });
  }
  row("grip command R2, grasps", fig("grip_R2", 1, 2));
  row("MCF-Net estimate R2, same windows", fig("estimate_R2", 1, 2));
  for (const auto& c : classes) {
    if (is_rest_class(c)) continue;
    row("grip command R2 " + c + " (estimate)", [&](const VariantSummary& s) {
      const auto g = s.grip_r2.find(c), e = s.estimate_r2.find(c);
      if (g == s.grip_r2.end()) return std::string("-");
      return g->second.text(2) + (e == s.estimate_r2.end() ? "" : " (" + e->second.text(2) + ")");
    });
  }
  row("grip command RMSE, grasps (N)", fig("grip_RMSE_N", 1, 2));
  row("MCF-Net estimate RMSE (N)", fig("estimate_RMSE_N", 1, 2));
  row("grip command R2, every window", fig("grip_session_R2", 1, 2));
  row("grip changes while held (per s)", fig("grip_changes_per_s", 1, 1));
  row("grip jerk while held (N/s³)", fig("grip_jerk_rms", 1, 0));
  row("target jerk while held (m/s³)", fig("target_jerk_rms", 1, 1));
  row("hand position RMSE (cm)", fig("hand_rmse_m", 100, 1));
  row("position target RMSE (cm)", fig("target_rmse_m", 100, 1));
  row("hand drift (cm/min)", fig("hand_drift_m_per_min", 100, 1));
  row("target drift (cm/min)", fig("target_drift_m_per_min", 100, 1));
  return md;
}

}  // namespace midhmi::eval
