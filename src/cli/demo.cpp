// midhmi demo: the whole interface on a session it has never seen. A new
// simulated subject (a seed and id the default models were not trained
// on) is decoded with the default model through the live Decoder, sample
// by sample; the results table goes to stdout and the report page to
// OUT/index.html.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <optional>
#include <iostream>
#include <nlohmann/json.hpp>

#include "args.hpp"
#include "cli_util.hpp"
#include "commands.hpp"
#include "sim_options.hpp"
#include "midhmi/core/statistics.hpp"
#include "midhmi/eval/decode_metrics.hpp"
#include "midhmi/eval/online_evaluation.hpp"
#include "midhmi/eval/session_calibration.hpp"
#include "midhmi/io/recording_file.hpp"
#include "midhmi/models/default_model.hpp"
#include "midhmi/models/model_file.hpp"
#include "midhmi/online/recording_player.hpp"
#include "midhmi/report/page.hpp"
#include "midhmi/sim/session_simulator.hpp"

namespace midhmi::cli {
namespace {

using Clock = std::chrono::steady_clock;

// The report's table of a decoding, from what the metrics kept of it.
report::DecodedSession decoded_session(const std::vector<std::string>& classes, const std::vector<eval::DecodedWindow>& kept) {
  report::DecodedSession s;
  s.source = "demo";
  s.classes = classes;
  s.hand_position.resize(Eigen::Index(kept.size()), 3);
  s.hand_orientation.resize(Eigen::Index(kept.size()), 4);
  s.robot_position.resize(Eigen::Index(kept.size()), 3);
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const eval::DecodedWindow& w = kept[i];
    s.t.push_back(w.t);
    s.window.push_back(w.window);
    s.valid.push_back(w.valid);
    s.pose_valid.push_back(w.pose_valid);
    s.predicted.push_back(w.predicted);
    s.gesture.push_back(w.gesture);
    s.force_estimate.push_back(w.force_estimate);
    s.grip_force.push_back(w.grip_force);
    s.hand_position.row(Eigen::Index(i)) = w.position.transpose();
    s.robot_position.row(Eigen::Index(i)) = w.target.transpose();
    s.hand_orientation.row(Eigen::Index(i)) << w.orientation.w(), w.orientation.x(), w.orientation.y(), w.orientation.z();
  }
  return s;
}

std::string pct(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f %%", 100 * v);
  return b;
}
std::string num(double v, const char* fmt) {
  char b[48];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

// "R2 | RMSE" of a fit, "- | -" without windows to score.
std::string fit(const eval::ForceFit& f) {
  return (f.windows > 1 ? num(f.r2, "%.2f") : std::string("-")) + " | " + (f.windows > 0 ? num(f.rmse, "%.2f N") : std::string("-"));
}
std::string fit(const std::map<std::string, eval::ForceFit>& fits, const std::string& grasp) {
  const auto f = fits.find(grasp);
  return f == fits.end() ? std::string("- | -") : fit(f->second);
}

void print_table(std::ostream& os, const eval::DecodeMetrics& m, const std::vector<std::string>& classes, double session_s,
                 const std::vector<double>& cost_us, double step_s, const std::string& estimator,
                 const std::string& other_estimator, const eval::DecodeMetrics& other) {
  os << "\n## Gestures (" << m.labelled_windows << " labelled windows)\n\n"
     << "| CA, arg-max of each window | CA, the decided gesture | transitions caught | median delay |\n"
     << "|---:|---:|---:|---:|\n"
     << "| " << pct(m.ca_raw) << " | " << pct(m.ca_debounced) << " | " << (m.transitions - m.missed_transitions) << " / "
     << m.transitions << " | " << num(1000 * m.median_delay_s, "%.0f ms") << " |\n";
  os << "\n## Grasps: online success (decided gesture within " << num(m.grasp_onset_s, "%.1f")
     << " s of the onset, held to the release), and force\n\n"
     << "| grasp | success | grip command R2 | grip command RMSE | estimate R2 | estimate RMSE |\n|---|---:|---:|---:|---:|---:|\n";
  int attempts = 0, successes = 0;
  for (const auto& c : classes) {
    const auto g = m.grasp_success.find(c);
    if (g == m.grasp_success.end()) continue;
    attempts += g->second.attempts;
    successes += g->second.successes;
    os << "| " << c << " | " << g->second.successes << " / " << g->second.attempts << " | " << fit(m.grip, c) << " | "
       << fit(m.force, c) << " |\n";
  }
  os << "| all | " << successes << " / " << attempts << " | " << fit(m.grip_all) << " | " << fit(m.force_all) << " |\n";
  if (m.held_s > 0)
    os << "\nWhile a grasp is held the grip command changes " << num(m.grip_changes_per_s, "%.1f") << " times per second (jerk "
       << num(m.grip_jerk_rms, "%.0f") << " N/s^3 RMS); over the whole session it reaches R2 " << num(m.grip_session.r2, "%.2f")
       << " against the force sensor.\n";
  os << "\n## Hand pose against motion capture (" << m.pose_samples << " windows)\n\n"
     << "| position estimator | position RMSE | drift | position target RMSE | orientation error (mean) | orientation error (p95) |\n"
     << "|---|---:|---:|---:|---:|---:|\n";
  for (const auto& [name, p] : {std::pair<std::string, const eval::DecodeMetrics*>{estimator + " (this decode)", &m},
                                std::pair<std::string, const eval::DecodeMetrics*>{other_estimator, &other}})
    os << "| " << name << " | " << num(100 * p->position_rmse_m, "%.1f cm") << " | "
       << num(100 * p->position_drift_m_per_min, "%.1f cm/min") << " | " << num(100 * p->target_rmse_m, "%.1f cm") << " | "
       << num(p->orientation_error_deg, "%.1f deg") << " | "
       << num(p->orientation_p95_deg, "%.1f deg") << " |\n";
  double total_us = 0;
  for (double c : cost_us) total_us += c;
  os << "\n## Decoding cost (this machine, one thread)\n\n"
     << "| per window step, median | p99 | CPU share of real time |\n|---:|---:|---:|\n"
     << "| " << num(percentile(cost_us, 0.5), "%.0f us") << " | " << num(percentile(cost_us, 0.99), "%.0f us") << " | "
     << num(100 * total_us * 1e-6 / session_s, "%.1f %%") << " |\n"
     << "\n(one window step is " << num(1000 * step_s, "%.1f ms") << " of signal; the session lasts "
     << num(session_s, "%.0f s") << ")\n";
}

// The model's multi-subject evaluation (M<suffix> beside M.safetensors,
// from `midhmi eval-online --json`), if it has one: ".online.json" as
// shipped, ".adapted.online.json" each person adapted first (--adapt-statistics).
std::optional<std::pair<std::filesystem::path, nlohmann::json>> stored_online_evaluation(const std::filesystem::path& model,
                                                                                         const std::string& suffix) {
  std::filesystem::path p = model;
  p.replace_extension(suffix);
  std::ifstream in(p);
  if (!in) return std::nullopt;
  try {
    return std::pair{p, nlohmann::json::parse(in)};
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(p.string() + ": not JSON (" + e.what() + ")");
  }
}

}  // namespace

int run_demo(int argc, char** argv) {
  Args args("demo",
            "Simulates a session of a new subject, decodes it with the default model through the live Decoder (sample "
            "by sample), prints the results and writes the report page.");
  args.option("model", "M.safetensors", "the model (default: the shipped default model of the profile)")
      .option("out", "DIR", "where the report goes (DIR/index.html)", "demo-report")
      .option("subject", "ID", "the simulated subject (of the demo's seed: the default models were trained on other people, seeds 101 and 102)", "9");
  add_simulation_options(args, {.seed = "909", .grasp_s = "10", .rest_s = "3", .repetitions = "2",
                                .seed_help = "the simulation seed (the default models used 101 and 102)"});
  args.option("save-recording", "R.h5", "also write the simulated session (e.g. for midhmi decode or report)");
  add_decoder_options(args);
  if (!args.parse(argc, argv, std::cout)) return 0;

  const sim::SimulationOptions so = simulation_options(args);
  const int subject_id = int(args.get_int("subject"));
  std::cerr << "midhmi demo: simulating subject " << subject_id << " (seed " << so.seed << ")\n";
  const io::Recording r = sim::simulate_session(so, sim::study_subject(so.seed, subject_id), 1);
  if (auto path = args.get_optional("save-recording")) io::write_recording(*path, r);
  const auto model = args.get_optional("model") ? std::filesystem::path(args.get("model"))
                                                : models::default_model_for(r.emg->channels());
  DecoderOptions dopt = decoder_options(args);
  if (!dopt.q_offset) {
    // The session's calibration, as a user makes it before teleoperating:
    // q_offset from the first 30 s of hand IMU and motion-capture orientations.
    dopt.q_offset = eval::session_q_offset(r, 30.0);
    if (const auto& q = dopt.q_offset)
      std::cerr << "midhmi demo: q_offset calibrated on the first 30 s: " << num(q->w(), "%.4f") << ", " << num(q->x(), "%.4f")
                << ", " << num(q->y(), "%.4f") << ", " << num(q->z(), "%.4f") << "\n";
  }
  Decoder d = Decoder::from_file(model, dopt);
  const auto& w = d.metadata().window;
  const double session_s = r.emg->t.back() - r.emg->t.front() + 1 / r.emg->rate_hz;
  std::cerr << "midhmi demo: decoding " << num(session_s, "%.0f") << " s with " << model.string() << "\n";

  std::vector<eval::DecodedWindow> kept;
  std::vector<double> cost_us;
  Clock::time_point resumed = Clock::now();
  online::play_recording(
      d, r,
      [&](const DecoderOutput& o) {
        // The decoder's work since the last output: the pushes of this window step.
        const auto now = Clock::now();
        if (o.window >= 0) cost_us.push_back(std::chrono::duration<double, std::micro>(now - resumed).count());
        kept.push_back(eval::DecodedWindow::of(o));
        resumed = Clock::now();
      },
      "simulated session");
  const auto metrics = eval::decode_metrics(r, kept, d.class_names(), w.length / w.rate_hz);

  // The other position estimator on the same session, for the pose table:
  // Soft-ZUPT (the paper's) drifts where the EKF (the default) corrects.
  DecoderOptions other_opt = dopt;
  other_opt.pose_estimator = dopt.pose_estimator == EstimatorKind::ekf ? EstimatorKind::soft_zupt : EstimatorKind::ekf;
  Decoder other = Decoder::from_file(model, other_opt);
  std::vector<eval::DecodedWindow> other_kept;
  online::play_recording(other, r, [&](const DecoderOutput& o) { other_kept.push_back(eval::DecodedWindow::of(o)); },
                          "simulated session");
  const auto other_metrics = eval::decode_metrics(r, other_kept, d.class_names(), w.length / w.rate_hz);

  std::cout << "# midhmi demo: subject " << r.subject << " (simulated, not seen in training), "
            << num(session_s, "%.0f") << " s, " << r.emg->channels() << " sEMG channels at " << num(r.emg->rate_hz, "%.0f")
            << " Hz\n";
  print_table(std::cout, metrics, d.class_names(), session_s, cost_us, double(w.step) / w.rate_hz, std::string(to_string(dopt.pose_estimator)),
              std::string(to_string(other_opt.pose_estimator)), other_metrics);

  // The same figures over many people the model never saw, as measured
  // when the model was made (`make default-models` runs midhmi eval-online):
  // one session is one draw.
  for (const char* suffix : {".online.json", ".adapted.online.json"})
    if (auto stored = stored_online_evaluation(model, suffix)) {
      const auto& [path, j] = *stored;
      std::cout << "\n## The same over " << j.value("description", std::string("unseen simulated people")) << " ("
                << path.filename().string() << ")\n\n"
                << eval::OnlineEvaluation::summaries_from_json(j, path.string()).markdown();
    }

  report::ReportOptions ro;
  ro.title = "midhmi demo: simulated subject " + r.subject;
  ro.recording_name = "simulated session of subject " + r.subject;
  ro.window_length_s = w.length / w.rate_hz;
  ro.decoded_name = std::string(to_string(dopt.pose_estimator));
  const std::string page = report::build_report(r, decoded_session(d.class_names(), kept), metrics, ro,
                                                {{std::string(to_string(other_opt.pose_estimator)), decoded_session(d.class_names(), other_kept)}});
  const std::filesystem::path out_dir = args.get("out");
  std::filesystem::create_directories(out_dir);
  OutputFile out((out_dir / "index.html").string());
  out.stream() << page;
  out.commit();
  std::cout << "\nReport: " << (out_dir / "index.html").string() << " (" << page.size() / 1024
            << " KiB; open it in a browser)\n";
  return 0;
}

}  // namespace midhmi::cli
