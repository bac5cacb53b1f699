// midhmi eval-online: what reaches the robot over many people a model never
// saw: simulated sessions of new subjects decoded through the Decoder one
// or more ways (force policies, position estimators), every figure as
// mean ± sd over the sessions (eval::evaluate_online).
#include <iostream>

#include "args.hpp"
#include "cli_util.hpp"
#include "commands.hpp"
#include "sim_options.hpp"
#include "midhmi/eval/online_evaluation.hpp"
#include "midhmi/models/default_model.hpp"

namespace midhmi::cli {

int run_eval_online(int argc, char** argv) {
  Args args("eval-online",
            "Decodes simulated sessions of people the model never saw, each calibrated on its first 30 s as a user would, "
            "through the live Decoder, and reports every figure of what reaches the robot (gesture, grasp success, the "
            "grip command and the position target, their smoothness) as mean ± sd over the sessions.");
  args.option("model", "M.safetensors", "the model (default: the shipped default model of the profile)")
      .option("people", "N", "people per seed", "5")
      .option("first-subject", "ID", "the first person's id (the default models saw other people: other seeds)", "11")
      .option("seeds", "N,N,...", "simulation seeds: the same people differ with each", "4242,4343");
  add_simulation_options(args, {.grasp_s = "8", .rest_s = "3", .repetitions = "2", .one_seed = false});
  args.option("force-policies", "P,P,...", "force policies to compare (latch, settled, continuous, smoothed)", "")
      .option("estimators", "E,E,...", "position estimators to compare (soft-zupt, ekf)", "")
      .flag("adapt-statistics", "adapt the model to each person first, without labels, on a second session of theirs "
            "(midhmi adapt)")
      .option("json", "FILE.json", "every session's metrics and the summaries")
      .option("markdown", "FILE.md", "the table, also printed on stdout");
  add_decoder_options(args);
  args.epilog(
      "Each combination of --force-policies and --estimators is one column (default: the decoder options').\n"
      "Example, the evaluation of docs/evaluation.md:\n"
      "  midhmi eval-online --people 5 --seeds 4242,4343 --force-policies latch,settled,continuous,smoothed");
  if (!args.parse(argc, argv, std::cout)) return 0;

  eval::OnlineEvaluationOptions o;
  o.simulation = simulation_options(args);
  o.people = int(args.get_int("people"));
  o.first_subject = int(args.get_int("first-subject"));
  o.adapt_statistics = args.has("adapt-statistics");
  o.seeds.clear();
  for (const auto& s : args.get_list("seeds")) o.seeds.push_back(std::uint64_t(std::stoull(s)));
  if (o.people < 1 || o.seeds.empty()) throw UsageError("--people must be at least 1 and --seeds name at least one seed");
  const DecoderOptions base = decoder_options(args);
  std::vector<std::string> policies = args.get_list("force-policies"), estimators = args.get_list("estimators");
  if (policies.empty()) policies.push_back(std::string(decoder::to_string(base.force.policy)));
  if (estimators.empty()) estimators.push_back(std::string(to_string(base.pose_estimator)));
  for (const auto& p : policies)
    for (const auto& e : estimators) {
      eval::DecodeVariant v{p + ", " + e, base};
      v.options.force.policy = decoder::parse_force_policy(p);
      v.options.pose_estimator = parse_estimator_kind(e);
      o.variants.push_back(v);
    }
  const auto model = args.get_optional("model") ? std::filesystem::path(args.get("model"))
                                                : models::default_model_for(o.simulation.device.channels());
  const auto e = eval::evaluate_online(model, o, [](int done, int total) {
    std::cerr << "\rmidhmi eval-online: " << done << " / " << total << " decodes" << std::flush;
  });
  std::cerr << "\n";
  const std::string md = "# midhmi eval-online: " + model.filename().string() + ", " + e.description + "\n\n" + e.markdown();
  std::cout << md;
  if (auto path = args.get_optional("markdown")) {
    OutputFile f(*path);
    f.stream() << md;
    f.commit();
  }
  if (auto path = args.get_optional("json")) {
    OutputFile f(*path);
    f.stream() << e.to_json().dump(1) << "\n";
    f.commit();
  }
  return 0;
}

}  // namespace midhmi::cli
