#include "sim_options.hpp"

#include "midhmi/sim/profiles.hpp"

namespace midhmi::cli {

void add_simulation_options(Args& args, const SimulationDefaults& d) {
  args.option("seed", "N", d.seed_help, d.seed)
      .option("profile", "midhmi|myo", "64-channel 2 kHz armband, or an 8-channel 200 Hz MYO", "midhmi")
      .option("grasp-s", "SECONDS", "how long each grasp is held (the paper: 15)", d.grasp_s)
      .option("rest-s", "SECONDS", "rest before each grasp", d.rest_s)
      .option("repetitions", "N", "how often each grasp appears per session", d.repetitions);
}

sim::SimulationOptions simulation_options(const Args& args) {
  sim::SimulationOptions o;
  o.device = sim::profile_by_name(args.get_choice("profile", {"midhmi", "myo"}));
  o.seed = std::uint64_t(args.get_int("seed"));
  o.plan.grasp_s = args.get_double("grasp-s");
  o.plan.rest_s = args.get_double("rest-s");
  o.plan.repetitions = int(args.get_int("repetitions"));
  if (!(o.plan.grasp_s >= 2.0)) throw UsageError("--grasp-s must be at least 2 s");
  if (!(o.plan.rest_s >= 0.5)) throw UsageError("--rest-s must be at least 0.5 s");
  if (o.plan.repetitions < 1) throw UsageError("--repetitions must be at least 1");
  return o;
}

}  // namespace midhmi::cli
