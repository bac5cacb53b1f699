#pragma once
// What reaches the robot, over many people a model never saw
// (`midhmi eval-online`, docs/evaluation.md): simulated sessions of new
// subjects, each calibrated as a user would (q_offset from its first 30 s)
// and decoded sample by sample through the Decoder under one or more
// option sets (force policies, position estimators), then scored by
// eval::decode_metrics; the figures as mean ± sample sd over the sessions.
// Optionally each person's model is first adapted to them without labels.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "midhmi/core/statistics.hpp"
#include "midhmi/decoder.hpp"
#include "midhmi/eval/decode_metrics.hpp"
#include "midhmi/sim/session_simulator.hpp"

namespace midhmi::eval {

/// One way of decoding: a name and the Decoder's options.
struct DecodeVariant {
  std::string name;
  DecoderOptions options;
};

struct OnlineEvaluationOptions {
  sim::SimulationOptions simulation;            ///< device profile and session plan
  int people = 5;                               ///< subjects per seed
  int first_subject = 11;                       ///< ids first_subject, first_subject + 1, ...
  std::vector<std::uint64_t> seeds = {4242, 4343};
  double calibration_s = 30.0;                  ///< q_offset from this much of each session (0: the model file's)
  /// Each person's model first adapted to them without labels
  /// (train::adapt_statistics) on a second session of theirs: the armband
  /// donned again, the same plan; the first session is decoded as without.
  bool adapt_statistics = false;
  std::vector<DecodeVariant> variants;          ///< at least one
};

/// One session decoded one way.
struct SessionScore {
  std::uint64_t seed = 0;
  int subject = 0;
  std::string variant;
  DecodeMetrics metrics;
};

/// A figure over the sessions: mean, sample standard deviation, count.
using Spread = MeanSd;

/// The figures of one variant over the sessions.
struct VariantSummary {
  std::string variant;
  std::map<std::string, Spread> figures;                       ///< by name (see online_figure_names())
  std::map<std::string, std::pair<long, long>> grasp_success;  ///< per grasp: successes, attempts (pooled)
  std::map<std::string, Spread> grip_r2, estimate_r2;          ///< per grasp
};

struct OnlineEvaluation {
  std::vector<SessionScore> sessions;
  std::vector<VariantSummary> summaries;  ///< in the order of the options' variants
  std::vector<std::string> classes;
  std::string description;  ///< who was decoded, e.g. "10 unseen simulated people (S11-S15, seeds 4242, 4343; 2 x 8 s grasps)"
  nlohmann::json to_json() const;
  /// The classes and summaries of a to_json() document (its sessions are
  /// left out); InputError naming `source` and the field that is wrong.
  static OnlineEvaluation summaries_from_json(const nlohmann::json& j, const std::string& source);
  /// Markdown tables: per variant, every figure as mean ± sd.
  std::string markdown() const;
};

/// The names of the figures in VariantSummary::figures, in table order:
/// CA_argmax, CA (debounced), grasp_success (per session), grip_R2 and
/// grip_RMSE_N (the command, grasp windows), estimate_R2 and estimate_RMSE_N
/// (MCF-Net's, the same windows), grip_session_R2 (every window),
/// grip_changes_per_s, grip_jerk_rms, target_jerk_rms, hand_rmse_m,
/// target_rmse_m, hand_drift_m_per_min, target_drift_m_per_min.
const std::vector<std::string>& online_figure_names();

/// `progress(done, total)` after each decode.
OnlineEvaluation evaluate_online(const std::filesystem::path& model, const OnlineEvaluationOptions& options,
                                 const std::function<void(int, int)>& progress = {});

}  // namespace midhmi::eval
