#include "midhmi/io/csv_import.hpp"

#include <algorithm>
#include <cmath>

#include "midhmi/core/error.hpp"
#include "midhmi/core/number_format.hpp"
#include "midhmi/io/csv.hpp"

namespace midhmi::io {

Recording import_csv(const std::vector<std::filesystem::path>& files, const CsvImportOptions& o) {
  if (files.empty()) throw ConfigError("import csv: no input files");
  if (!(o.rate_hz > 0)) throw ConfigError("import csv: the sampling rate (--rate) is required and must be positive");
  if (!o.file_labels.empty() && o.file_labels.size() != files.size())
    throw ConfigError("import csv: " + std::to_string(o.file_labels.size()) + " file labels for " + std::to_string(files.size()) + " files");
  if (!o.file_labels.empty() && o.label_column) throw ConfigError("import csv: give file labels or a label column, not both");

  Recording r;
  r.subject = o.subject;
  r.session = o.session;
  r.device = o.device;
  EmgStream emg;
  emg.rate_hz = o.rate_hz;
  emg.layout = o.layout;
  emg.pitch_mm = o.pitch_mm;
  LabelStream labels;
  labels.names = o.names;
  ForceStream force;
  force.rate_hz = o.rate_hz;
  std::vector<std::vector<float>> rows;
  std::vector<std::string> channel_names;
  double t_next = 0;

  for (std::size_t fi = 0; fi < files.size(); ++fi) {
    const CsvTable table = CsvTable::read(files[fi]);
    if (table.rows() == 0) throw InputError(table.source() + ": no samples");
    std::vector<std::size_t> cols;
    if (!o.emg_columns.empty()) {
      for (const auto& name : o.emg_columns) cols.push_back(table.column_index(name));
    } else {
      for (std::size_t c = 0; c < table.cols(); ++c)
        if (table.header()[c].rfind(o.emg_prefix, 0) == 0) cols.push_back(c);
      if (cols.empty()) throw InputError(table.source() + ": no column starts with '" + o.emg_prefix + "'");
    }
    std::vector<std::string> names;
    for (auto c : cols) names.push_back(table.header()[c]);
    if (fi == 0) channel_names = names;
    else if (names != channel_names)
      throw InputError(table.source() + ": its sEMG columns differ from those of " + files[0].string());

    // Time: the file's own column (shifted to follow the previous file) or the rate.
    std::vector<double> t(table.rows());
    if (o.time_column) {
      table.require_increasing(*o.time_column);
      const auto tc = table.column(*o.time_column);
      for (std::size_t k = 0; k < t.size(); ++k) t[k] = t_next + (tc[k] - tc[0]);
    } else {
      for (std::size_t k = 0; k < t.size(); ++k) t[k] = t_next + double(k) / o.rate_hz;
    }
    for (std::size_t k = 0; k < table.rows(); ++k) {
      emg.t.push_back(t[k]);
      std::vector<float> row;
      for (auto c : cols) row.push_back(float(table.value(k, c)));
      rows.push_back(std::move(row));
    }
    if (o.force_column) {
      const auto fc = table.column(*o.force_column);
      for (std::size_t k = 0; k < t.size(); ++k) {
        force.t.push_back(t[k]);
        force.value.push_back(fc[k]);
      }
    }
    const double t_end = t.back() + 1.0 / o.rate_hz;
    if (!o.file_labels.empty()) {
      const std::string& name = o.file_labels[fi];
      auto it = std::find(labels.names.begin(), labels.names.end(), name);
      if (it == labels.names.end()) {
        if (!o.names.empty()) throw ConfigError("import csv: file label '" + name + "' is not among the names");
        labels.names.push_back(name);
        it = labels.names.end() - 1;
      }
      labels.t_start.push_back(t.front());
      labels.t_end.push_back(t_end);
      labels.gesture.push_back(int(it - labels.names.begin()));
    } else if (o.label_column) {
      const std::size_t lc = table.column_index(*o.label_column);
      // Runs of equal labels become intervals.
      for (std::size_t k = 0; k < table.rows(); ++k) {
        const double v = table.value(k, lc);
        // A gesture index names a class; more than kMaxGestureIndex + 1 classes is no sEMG data set (and,
        // without names given, each would get a generated name).
        if (v != std::floor(v) || v < 0 || v > kMaxGestureIndex)
          throw InputError(table.source() + ":" + std::to_string(table.line_of(k)) + ": column '" + *o.label_column + "': " +
                           format_number(v) + " is not a gesture index (0, 1, 2, ... " + std::to_string(kMaxGestureIndex) + ")");
        const int g = int(v);
        if (!o.names.empty() && g >= int(o.names.size()))
          throw InputError(table.source() + ":" + std::to_string(table.line_of(k)) + ": column '" + *o.label_column +
                           "': gesture " + std::to_string(g) + " has no name (" + std::to_string(o.names.size()) + " names given)");
        const double t_row_end = k + 1 < table.rows() ? t[k + 1] : t_end;
        if (!labels.gesture.empty() && labels.gesture.back() == g && labels.t_end.back() == t[k]) {
          labels.t_end.back() = t_row_end;
        } else {
          labels.t_start.push_back(t[k]);
          labels.t_end.push_back(t_row_end);
          labels.gesture.push_back(g);
        }
      }
    }
    t_next = t_end + kFileGap;
  }
  emg.data.resize(Eigen::Index(rows.size()), Eigen::Index(channel_names.size()));
  for (std::size_t k = 0; k < rows.size(); ++k)
    for (std::size_t c = 0; c < rows[k].size(); ++c) emg.data(Eigen::Index(k), Eigen::Index(c)) = rows[k][c];
  r.emg = std::move(emg);
  if (o.label_column && labels.names.empty()) {
    int top = 0;
    for (int g : labels.gesture) top = std::max(top, g);
    for (int g = 0; g <= top; ++g) labels.names.push_back("gesture" + std::to_string(g));
  }
  if (!labels.gesture.empty()) r.labels = std::move(labels);
  if (o.force_column) r.force = std::move(force);
  return r;
}

}  // namespace midhmi::io
