// midhmi eval-force: MCF-Net emg_only against ridge regression on real MYO
// recordings with a grip-force sensor, by one of three protocols
// (eval/force_evaluation.hpp, docs/evaluation.md).
#include <chrono>
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "cli_util.hpp"
#include "commands.hpp"
#include "training_data.hpp"
#include "midhmi/eval/force_evaluation.hpp"

namespace midhmi::cli {

int run_eval_force(int argc, char** argv) {
  Args args("eval-force",
            "Grasp force on real recordings (e.g. ../shared/data/myo-grip-force). --protocol with-rest: every squeeze in turn "
            "is left out with the rest around it (from the midpoint after the previous squeeze to the midpoint before the "
            "next), MCF-Net emg_only trains on everything else; squeeze: the left-out squeeze's windows alone, trained on the "
            "other squeezes; across: one recording of a person left out whole, trained on the person's others. MCF-Net runs "
            "over the tested stretch as one sequence (--force-epochs, the window and sizes of the training options); ridge "
            "regression on per-channel features of the same windows beside it. R2 and RMSE of the window-mean force, per "
            "fold and their medians.");
  args.required("data", "DIR", "a folder of recording_*.csv (t, emg0..emg7 at 200 Hz, force_n or force_adc)")
      .option("protocol", "with-rest|squeeze|across", "how a fold is cut", "with-rest")
      .option("features", "GROUPS", "ridge's per-channel features, comma-separated (RMS, MAV, WL, HTD, ...)", "RMS,WL")
      .flag("linear-features", "ridge on the features themselves, not on log(1 + feature)")
      .option("ridge-alpha", "A", "ridge's regularisation on z-scored features", "1")
      .option("on-fraction", "F", "a squeeze: force above this fraction of the recording's maximum", "0.1")
      .option("json", "FILE.json", "{\"protocol\", \"folds\", \"median_r2\": {\"mcf\", \"ridge\"}, ...} and every fold")
      .flag("per-fold", "also print every fold (recording,squeeze,windows,R2 MCF-Net,RMSE MCF-Net,R2 ridge,RMSE ridge,unit)");
  add_training_options(args);
  if (!args.parse(argc, argv, std::cout)) return 0;
  eval::ForceSetup s;
  s.config = training_config(args);
  try {
    s.protocol = eval::protocol_from_name(args.get("protocol"));
  } catch (const ConfigError& e) {
    throw UsageError(std::string("--protocol: ") + e.what());
  }
  s.features = args.get("features");
  s.log_features = !args.has("linear-features");
  s.ridge_alpha = args.get_double("ridge-alpha");
  eval::SqueezeOptions so;
  so.on_fraction = args.get_double("on-fraction");
  if (!(so.on_fraction > 0 && so.on_fraction < 1)) throw UsageError("--on-fraction must lie in (0, 1)");
  const auto recordings = eval::read_grip_force(args.get("data"), so);
  const auto t0 = std::chrono::steady_clock::now();
  const auto folds = eval::run_force_evaluation(recordings, s, [](const eval::ForceFold& f) {
    std::fprintf(stderr, "midhmi eval-force: %s squeeze %d: R2 MCF-Net %.3f, ridge %.3f\n", f.recording.c_str(), f.squeeze,
                 f.r2_net, f.r2_ridge);
  });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  eval::ForceSummary summary;
  try {
    summary = eval::summarise_force(s.protocol, folds);
  } catch (const InputError& e) {
    throw InputError(args.get("data") + ": " + e.what());
  }
  std::cout << summary.markdown();
  if (args.has("per-fold")) {
    std::cout << "\n";
    for (const auto& f : folds)
      std::cout << f.recording << "," << f.squeeze << "," << f.windows << "," << f.r2_net << "," << f.rmse_net << "," << f.r2_ridge
                << "," << f.rmse_ridge << "," << f.unit << "\n";
  }
  if (auto path = args.get_optional("json")) {
    nlohmann::json j = summary.to_json();
    j["seconds"] = seconds;
    OutputFile f(*path);
    f.stream() << j.dump(1) << "\n";
    f.commit();
  }
  std::cerr << "midhmi eval-force: " << folds.size() << " folds in " << int(seconds) << " s\n";
  return 0;
}

}  // namespace midhmi::cli
