// midhmi decode: offline decoding of a recording through the same Decoder
// as online, one output row per window step, and metrics against the
// recording's ground truth.
#include <fstream>
#include <iostream>

#include "args.hpp"
#include "cli_util.hpp"
#include "commands.hpp"
#include "midhmi/core/number_format.hpp"
#include "midhmi/decoder/output_columns.hpp"
#include "midhmi/eval/decode_metrics.hpp"
#include "midhmi/io/csv.hpp"
#include "midhmi/io/recording_check.hpp"
#include "midhmi/io/recording_file.hpp"
#include "midhmi/models/default_model.hpp"
#include "midhmi/online/recording_player.hpp"

namespace midhmi::cli {

DecoderOptions decoder_options(const Args& args) {
  DecoderOptions o;
  o.gesture_policy = decoder::parse_gesture_policy(args.get_choice("gesture-policy", {"evidence", "debounce"}));
  o.debounce_windows = int(args.get_int("debounce"));
  o.evidence_restart_windows = int(args.get_int("evidence-restart"));
  if (o.evidence_restart_windows < 0) throw UsageError("--evidence-restart must be 0 (never) or more windows");
  o.evidence_margin = args.get_double("evidence-margin");
  if (!(o.evidence_margin >= 0)) throw UsageError("--evidence-margin must be 0 (none) or more nats");
  o.regrasp_debounce_windows = int(args.get_int("regrasp-debounce"));
  o.regrasp_onset_windows = int(args.get_int("regrasp-onset"));
  o.probability_windows = int(args.get_int("probability-windows"));
  if (o.probability_windows < 1 || o.probability_windows > 64)
    throw UsageError("--probability-windows: " + std::to_string(o.probability_windows) + " is not 1 to 64 windows");
  o.force.policy = decoder::parse_force_policy(args.get_choice("force-policy", {"latch", "settled", "continuous", "smoothed"}));
  o.force.latch_windows = int(args.get_int("latch-windows"));
  o.force.smoothing_windows = args.get_double("smoothing-windows");
  if (o.force.latch_windows < 1) throw UsageError("--latch-windows must be at least 1");
  if (!(o.force.smoothing_windows >= 1)) throw UsageError("--smoothing-windows must be at least 1");
  o.pose_estimator = parse_estimator_kind(args.get_choice("estimator", {"soft-zupt", "ekf"}));
  if (const std::string detector = args.get_choice("detector", {"auto", "mlp", "shoe", "ared", "mav"}); detector != "auto")
    o.pose_detector = parse_detector_kind(detector);
  o.watchdog_s = args.get_double("watchdog");
  o.max_speed_m_s = args.get_double("max-speed");
  if (auto q = args.get_optional("q-offset")) o.q_offset = parse_quaternion(*q, "--q-offset");
  return o;
}

// The defaults shown are DecoderOptions' own, so that the command line
// and a program that links the Decoder start from the same choices.
void add_decoder_options(Args& args) {
  const DecoderOptions d;
  args.option("gesture-policy", "evidence|debounce",
              "the gesture: the grasp with the most evidence since the grasp began, or the paper's debounced arg-max (docs/decoder.md)",
              std::string(decoder::to_string(d.gesture_policy)))
      .option("debounce", "N", "windows of the same prediction before the gesture changes to or from rest", std::to_string(d.debounce_windows))
      .option("evidence-restart", "N",
              "evidence: windows leaning to another grasp after which a held grasp is decided anew (0: never)",
              std::to_string(d.evidence_restart_windows))
      .option("evidence-margin", "NATS",
              "evidence: how much more summed log-probability another grasp needs than the held one to take its place (0: none)",
              format_number(d.evidence_margin))
      .option("regrasp-debounce", "N",
              "debounce: windows of the same prediction before the gesture changes from a held grasp straight to another (the "
              "paper's: the --debounce value)",
              std::to_string(d.regrasp_debounce_windows))
      .option("regrasp-onset", "N", "debounce: windows after a grasp's onset during which a change to another grasp needs only --debounce",
              std::to_string(d.regrasp_onset_windows))
      .option("probability-windows", "N", "debounce: the decision is the arg-max of the mean probabilities of this many windows (1: each window's own)",
              std::to_string(d.probability_windows))
      .option("force-policy", "latch|settled|continuous|smoothed",
              "the grip command: the paper's latch (the first windows' mean, held), the settled estimate held, every estimate, or "
              "their moving average (docs/decoder.md)",
              std::string(decoder::to_string(d.force.policy)))
      .option("latch-windows", "N", "latch: estimates averaged before the command is held", std::to_string(d.force.latch_windows))
      .option("smoothing-windows", "N", "smoothed: the moving average's time constant, in windows", format_number(d.force.smoothing_windows))
      .option("estimator", "soft-zupt|ekf", "hand position estimator (soft-zupt: the paper's)", std::string(to_string(d.pose_estimator)))
      .option("detector", "auto|mlp|shoe|ared|mav", "stationarity detector (auto: the model's MLP if it has one)", "auto")
      .option("watchdog", "SECONDS", "a needed stream silent longer than this makes the command hold", format_number(d.watchdog_s))
      .option("max-speed", "M_S", "the command's translation limit", format_number(d.max_speed_m_s))
      .option("q-offset", "W,X,Y,Z", "this session's world_q_imuworld (midhmi calibrate), in place of the model file's");
}

int run_decode(int argc, char** argv) {
  Args args("decode",
            "Decodes a recording sample by sample through the same Decoder as online, writes one row per window step, "
            "and (with --metrics) scores it against the recording's ground truth.");
  args.option("model", "M.safetensors", "the model file (default: the shipped default model for the recording's channels)")
      .required("recording", "R.h5", "the recording")
      .required("out", "DECODED.csv", "one row per window step ('-' for stdout)")
      .option("metrics", "METRICS.json", "gesture CA before and after the debounce, transition delay, force R2, pose errors");
  add_decoder_options(args);
  args.epilog(
      "Columns: t (s, the window's last sEMG sample), window, valid, flags, predicted, gesture, p_<class>...,\n"
      "force_estimate, grip_force (N), pose_valid, hand_px, hand_py, hand_pz (m), hand_qw..hand_qz,\n"
      "delta_px..delta_pz, robot_px..robot_pz, robot_qw..robot_qz.");
  if (!args.parse(argc, argv, std::cout)) return 0;
  const std::string recording_path = args.get("recording");
  const io::Recording r = io::read_untrusted_recording(recording_path);
  const auto model_path = args.get_optional("model") ? std::filesystem::path(args.get("model"))
                                                     : models::default_model_for(r.emg ? r.emg->channels() : 0);
  DecoderOptions options = decoder_options(args);
  options.hand_pose = r.hand_imu && r.hand_imu->size() > 0;  // a recording without a hand IMU: gesture and grip only
  Decoder d = Decoder::from_file(model_path, options);
  const std::vector<std::string> header = decoder::output_columns(d.class_names());
  OutputFile out(args.get("out"));
  io::CsvWriter csv(out.stream(), header);
  std::vector<eval::DecodedWindow> kept;
  std::vector<double> row(header.size());
  online::play_recording(
      d, r,
      [&](const DecoderOutput& o) {
        decoder::output_row(o, row);
        csv.row(row);
        kept.push_back(eval::DecodedWindow::of(o));
      },
      recording_path);
  out.commit();
  if (auto path = args.get_optional("metrics")) {
    const auto m = eval::decode_metrics(r, kept, d.class_names(), d.window_length() / d.emg_rate_hz());
    OutputFile mf(*path);
    mf.stream() << m.to_json().dump(2) << "\n";
    mf.commit();
  }
  const auto& s = d.stats();
  std::cerr << "midhmi decode: " << s.windows << " windows (" << s.invalid_windows << " invalid), rejected samples: emg "
            << s.rejected_emg << ", hand " << s.rejected_hand << ", forearm " << s.rejected_forearm << "\n";
  return 0;
}

}  // namespace midhmi::cli
