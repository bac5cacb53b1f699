// midhmi import: bringing recordings of other formats into midhmi's
// (docs/recording-format.md).
#include <filesystem>
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "midhmi/io/csv_import.hpp"
#include "midhmi/io/myo_dataset.hpp"
#include "midhmi/io/recording_file.hpp"

namespace midhmi::cli {
namespace {

int import_myo(int argc, char** argv) {
  Args args("import myo-armband-dataset",
            "Imports the Myo Armband Dataset (evaluation part): one recording per subject and session, OUT/<subject>_<session>.h5, "
            "the 28 repetitions joined with 1 s gaps and labelled from the file index (gesture = index % 7).");
  args.positional("DIR", "the data set's folder (e.g. ../shared/data/myo-armband-evaluation)")
      .required("out", "OUTDIR", "output folder (created)");
  if (!args.parse(argc, argv, std::cout)) return 0;
  const std::filesystem::path out = args.get("out");
  std::filesystem::create_directories(out);
  for (const auto& s : io::find_myo_sessions(args.get("DIR"))) {
    const auto r = io::read_myo_session(s.dir, s.subject, s.session);
    io::write_recording(out / (s.subject + "_" + s.session + ".h5"), r);
  }
  return 0;
}

int import_csv(int argc, char** argv) {
  Args args("import csv",
            "Imports sEMG from CSV files (one row per sample, columns by header name) into one recording. Several files are "
            "joined in order with 1 s gaps; labels come from one name per file (--file-labels) or a column of gesture "
            "indices (--label-column).");
  io::CsvImportOptions o;  // its defaults are the options' defaults
  args.positional("FILES", "comma-separated CSV files")
      .required("out", "OUT.h5", "the recording to write")
      .option("rate", "HZ", "the sEMG sampling rate", &o.rate_hz, true)
      .option("columns", "LIST", "sEMG columns by name (default: every column starting with --prefix)", &o.emg_columns)
      .option("prefix", "TEXT", "sEMG column prefix", &o.emg_prefix)
      .option("time-column", "NAME", "timestamps in seconds (default: sample index / rate)", &o.time_column)
      .option("file-labels", "LIST", "one gesture name per file", &o.file_labels)
      .option("label-column", "NAME", "a column of gesture indices", &o.label_column)
      .option("names", "LIST", "gesture names, in index order", &o.names)
      .option("force-column", "NAME", "grasp force in newtons", &o.force_column)
      .option("subject", "NAME", "subject name", &o.subject)
      .option("session", "NAME", "session name", &o.session)
      .option("device", "NAME", "device description", &o.device)
      .option("layout", "RxC", "electrode grid, e.g. 4x16", &o.layout);
  if (!args.parse(argc, argv, std::cout)) return 0;
  std::vector<std::filesystem::path> files;
  for (const auto& f : args.get_list("FILES")) files.emplace_back(f);
  io::write_recording(args.get("out"), io::import_csv(files, o));
  return 0;
}

}  // namespace

int run_import(int argc, char** argv) {
  const std::string usage = "usage: midhmi import csv|myo-armband-dataset ... (see midhmi import <kind> --help)";
  if (argc < 2) throw UsageError(usage);
  const std::string kind = argv[1];
  if (kind == "--help" || kind == "-h") {
    std::cout << usage << "\n\n  csv                  sEMG from CSV files\n  myo-armband-dataset  the Myo Armband Dataset's layout\n";
    return 0;
  }
  if (kind == "myo-armband-dataset") return import_myo(argc - 1, argv + 1);
  if (kind == "csv") return import_csv(argc - 1, argv + 1);
  throw UsageError("unknown import kind '" + kind + "'\n" + usage);
}

}  // namespace midhmi::cli
