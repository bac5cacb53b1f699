// midhmi simulate: synthetic sessions with ground truth (docs/simulator.md).
#include <filesystem>
#include <iostream>
#include <string>

#include "args.hpp"
#include "commands.hpp"
#include "sim_options.hpp"
#include "midhmi/io/recording_file.hpp"
#include "midhmi/sim/session_simulator.hpp"

namespace midhmi::cli {

int run_simulate(int argc, char** argv) {
  Args args("simulate",
            "Simulates sessions of the MI-DHMI protocol (synthetic data with exact ground truth) and writes one "
            "recording per session: OUT/S01_session1.h5, ...");
  args.required("out", "DIR", "output folder (created)")
      .option("subjects", "N", "number of subjects", "2")
      .option("sessions", "N", "sessions per subject", "5")
      .option("first-subject", "ID", "id of the first subject (subjects differ by id)", "1");
  add_simulation_options(args, {});
  args.flag("fixed-wrist", "keep the wrist neutral (no pronation or flexion while grasping)")
      .option("emg-dc-offset-mv", "MIN,MAX", "add a DC offset to each sEMG channel, drawn per session in [MIN, MAX] mV")
      .flag("quiet", "no progress line per session");
  if (!args.parse(argc, argv, std::cout)) return 0;
  sim::SimulationOptions o = simulation_options(args);
  o.plan.free_wrist = !args.has("fixed-wrist");
  if (args.has("emg-dc-offset-mv")) {
    const auto range = args.get_list("emg-dc-offset-mv");
    if (range.size() != 2) throw UsageError("--emg-dc-offset-mv takes MIN,MAX in millivolts");
    try {
      o.emg_dc_offset_min_uv = 1000.0 * std::stod(range[0]);
      o.emg_dc_offset_max_uv = 1000.0 * std::stod(range[1]);
    } catch (const std::exception&) {
      throw UsageError("--emg-dc-offset-mv: '" + args.get("emg-dc-offset-mv") + "' is not two numbers");
    }
    if (!(o.emg_dc_offset_min_uv <= o.emg_dc_offset_max_uv)) throw UsageError("--emg-dc-offset-mv: MIN must not exceed MAX");
  }
  const long subjects = args.get_int("subjects"), sessions = args.get_int("sessions"), first = args.get_int("first-subject");
  if (subjects < 1 || sessions < 1) throw UsageError("--subjects and --sessions must be at least 1");
  const std::filesystem::path out = args.get("out");
  std::filesystem::create_directories(out);
  for (long s = first; s < first + subjects; ++s) {
    const sim::Subject subject = sim::study_subject(o.seed, int(s));
    for (long k = 1; k <= sessions; ++k) {
      const io::Recording r = sim::simulate_session(o, subject, int(k));
      const auto path = out / (r.subject + "_" + r.session + ".h5");
      io::write_recording(path, r);
      if (!args.has("quiet"))
        std::cerr << "midhmi simulate: " << path.string() << " (" << r.emg->t.back() + 1 / r.emg->rate_hz << " s)\n";
    }
  }
  return 0;
}

}  // namespace midhmi::cli
