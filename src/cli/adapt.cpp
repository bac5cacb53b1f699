// midhmi adapt: a trained model adapted to a new user without labels, by
// re-estimating ADF-Net's BatchNorm statistics on the user's recordings
// (train::adapt_statistics, docs/training.md).
#include <cstdio>
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "training_data.hpp"
#include "midhmi/core/number_format.hpp"
#include "midhmi/train/statistics_adaptation.hpp"

namespace midhmi::cli {

int run_adapt(int argc, char** argv) {
  Args args("adapt",
            "Adapts a trained model to a new user without labels: ADF-Net's BatchNorm statistics are re-estimated on the "
            "user's recordings (a few minutes of wearing the armband and making the grasps, in any order), every weight "
            "kept. Labels in the recordings are not read.");
  args.required("model", "MODEL.safetensors", "the trained model (for example models/default-midhmi.safetensors)")
      .required("recording", "FILES_OR_DIRS", "the user's recordings (.h5), labelled or not")
      .required("out", "ADAPTED.safetensors", "the adapted model file to write")
      .option("max-rest-share", "F", "at most this share of the windows is rest (as the model reads them); more are left out",
              format_number(train::StatisticsAdaptationOptions{}.max_rest_share))
      .option("seed", "N", "the shuffle of the windows into batches", "1")
      .option("threads", "N", "worker threads", "1")
      .flag("quiet", "no summary line");
  args.epilog(
      "Example:\n"
      "  midhmi adapt --model models/default-midhmi.safetensors --recording me_warmup.h5 --out me.safetensors\n"
      "  midhmi decode --model me.safetensors --recording me_task.h5 --out decoded.jsonl");
  if (!args.parse(argc, argv, std::cout)) return 0;
  train::StatisticsAdaptationOptions o;
  o.seed = std::uint64_t(args.get_int("seed"));
  o.threads = int(args.get_int("threads"));
  o.max_rest_share = args.get_double("max-rest-share");
  if (!(o.max_rest_share > 0 && o.max_rest_share < 1)) throw UsageError("--max-rest-share must lie in (0, 1)");
  if (o.threads < 1) throw UsageError("--threads must be at least 1");
  const train::ParentModel parent = train::ParentModel::read(args.get("model"));
  const train::RecordingSet recordings = read_recordings(args.get_list("recording"), "--recording");
  train::StatisticsAdaptation a = train::adapt_statistics(parent, recordings, o);
  a.file.write(args.get("out"));
  if (!args.has("quiet")) {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "midhmi adapt: wrote %s; %d BatchNorm layers of ADF-Net re-estimated on %ld windows (%.0f s of sEMG, %zu "
                  "recordings; %.0f %% of the windows read as rest, %ld of them left out; activity ratio %.1f)\n",
                  args.get("out").c_str(), a.batchnorms, a.windows, a.seconds, recordings.recordings.size(), 100.0 * a.rest_share,
                  a.rest_left_out, a.activity_ratio);
    std::cerr << buf;
  }
  return 0;
}

}  // namespace midhmi::cli
