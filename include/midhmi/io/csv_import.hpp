#pragma once
// A generic importer from CSV files into a recording, so that any public
// sEMG data set can be brought in with a small conversion: columns chosen
// by header name, the sampling rate given, one label per file or a label
// column, an optional time column. Several files are joined in order, each
// starting kFileGap seconds after the previous one ends (a gap, so that no
// window spans two files).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "midhmi/io/recording.hpp"

namespace midhmi::io {

/// The largest gesture index a label column may hold (1024 classes).
inline constexpr int kMaxGestureIndex = 1023;

/// Which columns hold what, at what rate, and the session's description.
struct CsvImportOptions {
  double rate_hz = 0;                    ///< required
  std::vector<std::string> emg_columns;  ///< by name; empty: every column starting with emg_prefix
  std::string emg_prefix = "emg";  ///< emg_columns' default: every column whose name starts with this
  std::optional<std::string> time_column;   ///< seconds; absent: t = k / rate_hz
  std::optional<std::string> label_column;  ///< per-row gesture index (integers 0 .. kMaxGestureIndex); or:
  std::vector<std::string> file_labels;     ///< one gesture name per file (with `names`)
  std::vector<std::string> names;           ///< the gesture names; default: the file labels in order of appearance
  std::optional<std::string> force_column;  ///< newtons
  /// The recording's description fields and, for the sEMG, its electrode layout ("rows x columns").
  ///@{
  std::string subject, session, device = "csv import", layout;
  ///@}
  double pitch_mm = 0;  ///< mm, electrode pitch (0: unknown)
};

inline constexpr double kFileGap = 1.0;  ///< s of gap between two files joined into one recording

/// InputError naming the file, line and column for any bad field.
Recording import_csv(const std::vector<std::filesystem::path>& files, const CsvImportOptions& options);

}  // namespace midhmi::io
