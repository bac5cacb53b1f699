#pragma once
// The simulation options that `midhmi simulate` and `midhmi demo` share:
// --profile, --seed, --grasp-s, --rest-s, --repetitions, read and checked.
#include "args.hpp"
#include "midhmi/sim/session_simulator.hpp"

namespace midhmi::cli {

/// UsageError naming the option out of range.
sim::SimulationOptions simulation_options(const Args& args);

}  // namespace midhmi::cli
