// midhmi report: a self-contained HTML page of a decoding against its
// recording's ground truth (docs/report.md).
#include <filesystem>
#include <iostream>

#include "args.hpp"
#include "cli_util.hpp"
#include "commands.hpp"
#include "midhmi/core/error.hpp"
#include "midhmi/eval/decode_metrics.hpp"
#include "midhmi/io/recording_check.hpp"
#include "midhmi/io/recording_file.hpp"
#include "midhmi/io/safetensors.hpp"
#include "midhmi/models/model_file.hpp"
#include "midhmi/models/network_config.hpp"
#include "midhmi/report/decoded_csv.hpp"
#include "midhmi/report/html.hpp"
#include "midhmi/report/page.hpp"

namespace midhmi::cli {
namespace {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// The window length of the model that decoded, and a check that its
// classes are the table's: a table decoded by one model and scored with
// another's window would be scored against the wrong label times.
double model_window(const std::filesystem::path& path, const report::DecodedSession& d) {
  const auto file = io::SafetensorsFile::read(path);
  const auto it = file.metadata().find("midhmi");
  if (it == file.metadata().end()) throw InputError(path.string() + ": no __metadata__ key 'midhmi': not a midhmi model file");
  const auto meta = models::ModelMetadata::parse(it->second, path.string());
  if (meta.networks.contains("adf")) {
    const auto classes = models::AdfConfig::from_json(meta.networks.at("adf"), "adf").classes;
    if (classes != d.classes)
      throw InputError(d.source + " was not decoded by " + path.string() + ": its classes are (" + join(d.classes) +
                       "), the model's (" + join(classes) + ")");
  }
  return meta.window.length / meta.window.rate_hz;
}

}  // namespace

int run_report(int argc, char** argv) {
  Args args("report",
            "Writes DIR/index.html: the decode's metrics, the gesture timeline (true and decoded), grasp force, the hand "
            "trajectory against motion capture, the sEMG energy map and the confusion matrix, as one self-contained page.");
  args.required("decoded", "DECODED.csv", "the output of `midhmi decode --out`")
      .required("recording", "R.h5", "the recording that was decoded (its ground truth)")
      .required("out", "DIR", "output folder (created); the page is DIR/index.html")
      .option("model", "M.safetensors", "the model that decoded: its window length, and a check of its class names")
      .option("window", "SECONDS", "the model's window length, without --model (a window is scored at its centre)", "0.075")
      .option("title", "TEXT", "the page's title", "midhmi decoding report")
      .option("name", "TEXT", "the decoding's label in the trajectory plots", "decoded")
      .option("compare", "NAME=DECODED.csv,...", "other decodings of the recording whose hand paths the trajectory plots add "
                                                "(e.g. ekf=ekf.csv: the other position estimator)")
      .option("max-points", "N", "points per plotted time series (longer series are downsampled)", "1600");
  args.epilog(
      "Plots (svg ids): plot-gesture-timeline, plot-force, plot-trajectory-xy, plot-trajectory-xz,\n"
      "plot-trajectory-yz, plot-emg-energy, plot-confusion. A stream the recording lacks is said in text\n"
      "instead (missing-force, missing-mocap, missing-emg, missing-labels, missing-confusion).");
  if (!args.parse(argc, argv, std::cout)) return 0;
  const std::filesystem::path decoded_path = args.get("decoded"), recording_path = args.get("recording");
  const std::filesystem::path out_dir = args.get("out");
  const long max_points = args.get_int("max-points");
  if (max_points < 16) throw UsageError("--max-points: " + std::to_string(max_points) + " is too few (at least 16)");

  const report::DecodedSession decoded = report::read_decoded(decoded_path);
  const io::Recording recording = io::read_untrusted_recording(recording_path);
  report::ReportOptions o;
  o.title = args.get("title");
  o.recording_name = recording_path.filename().string();
  o.max_points = std::size_t(max_points);
  o.window_length_s = args.get_optional("model") ? model_window(args.get("model"), decoded) : args.get_double("window");
  if (!(o.window_length_s > 0) || o.window_length_s > 10)
    throw UsageError("--window: " + report::format_value(o.window_length_s) + " s is not a window length (0 to 10 s)");
  report::check_matches(recording, decoded, o);
  o.decoded_name = args.get("name");
  std::vector<report::ComparedDecoding> compared;
  for (const std::string& item : args.get_list("compare")) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
      throw UsageError("--compare: '" + item + "' is not NAME=DECODED.csv");
    compared.push_back({item.substr(0, eq), report::read_decoded(item.substr(eq + 1))});
  }
  const auto metrics = eval::decode_metrics(recording, decoded.windows(), decoded.classes, o.window_length_s);
  const std::string page = report::build_report(recording, decoded, metrics, o, compared);

  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec || !std::filesystem::is_directory(out_dir))
    throw Error(out_dir.string() + ": cannot create the output folder" + (ec ? " (" + ec.message() + ")" : ""));
  const auto index = out_dir / "index.html";
  OutputFile out(index.string());
  out.stream() << page;
  out.commit();
  std::cerr << "midhmi report: " << index.string() << " (" << page.size() / 1024 << " KiB, " << decoded.size()
            << " windows)\n";
  return 0;
}

}  // namespace midhmi::cli
