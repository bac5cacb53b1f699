#pragma once
// The simulation options that `midhmi simulate` and `midhmi demo` share:
// --profile, --seed, --grasp-s, --rest-s, --repetitions, read and checked.
#include "args.hpp"
#include "midhmi/sim/session_simulator.hpp"

namespace midhmi::cli {

/// The defaults a command gives those options.
struct SimulationDefaults {
  const char* seed = "7";
  const char* grasp_s = "15";
  const char* rest_s = "3";
  const char* repetitions = "1";
  const char* seed_help = "the same seed gives byte-identical files";
};

/// Declares --profile, --seed, --grasp-s, --rest-s, --repetitions.
void add_simulation_options(Args& args, const SimulationDefaults& defaults);

/// UsageError naming the option out of range.
sim::SimulationOptions simulation_options(const Args& args);

}  // namespace midhmi::cli
