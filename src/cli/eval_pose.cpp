// midhmi eval-pose: the hand pose pipelines on trials with reference
// positions (the PyShoe VICON trials), by the dataset authors' metric.
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "trial_selection.hpp"
#include "midhmi/eval/pose_evaluation.hpp"

namespace midhmi::cli {

int run_eval_pose(int argc, char** argv) {
  Args args("eval-pose",
            "Runs naive integration and Soft-ZUPT (with the trials' labels and with SHOE) on every trial of a folder "
            "of IMU CSVs with px, py, pz reference positions, and prints the ARMSE table of docs/evaluation.md.");
  args.required("data", "DIR", "folder of trial CSVs (e.g. ../shared/data/pyshoe-vicon)")
      .option("label-column", "NAME", "the trials' stationarity labels", "zv_vicon")
      .option("shoe-threshold", "G", "SHOE threshold, one for all trials", "500000")
      .option("mlp-model", "M.safetensors", "also Soft-ZUPT and the EKF with this model's stationarity MLP")
      .option("half", "all|odd|even", "every trial, or every other one in natural name order (odd: 1st, 3rd, ...)", "all")
      .option("reference-handedness", "left|right",
              "handedness of the files' px, py, pz (the PyShoe VICON files are left-handed; see docs/evaluation.md)", "left");
  if (!args.parse(argc, argv, std::cout)) return 0;
  const auto trials = select_trials({args.get("data")}, args.get_choice("half", {"all", "odd", "even"}), "--data");
  eval::PoseEvaluationOptions options;
  options.label_column = args.get("label-column");
  options.reference_left_handed = args.get_choice("reference-handedness", {"left", "right"}) == "left";
  auto methods = eval::pyshoe_methods(args.get_double("shoe-threshold"));
  if (auto model = args.get_optional("mlp-model")) {
    load_mlp_detector(*model);  // a file without the MLP fails before the run
    // The SHOE rows with the MLP in SHOE's place: the same estimators and parameters.
    const std::vector<eval::PoseMethod> shoe_rows = {methods[2], methods[4]};
    for (eval::PoseMethod m : shoe_rows) {
      m.label = m.config.estimator.kind == EstimatorKind::ekf ? "ZUPT-EKF, stationarity MLP" : "Soft-ZUPT, stationarity MLP";
      m.config.detector.kind = DetectorKind::mlp;
      m.config.detector.make = [path = *model] { return load_mlp_detector(path); };
      methods.push_back(m);
    }
  }
  const auto result = eval::evaluate_pose(trials, methods, options);
  std::cout << eval::to_markdown(result);
  return 0;
}

}  // namespace midhmi::cli
