#pragma once
// The report page: one self-contained HTML file (inline CSS and SVG, no
// script, no font or image fetched) that shows a decoding next to the
// recording's ground truth. docs/report.md lists what it shows and the ids
// of its plots.
#include <string>
#include <vector>

#include "midhmi/eval/decode_metrics.hpp"
#include "midhmi/io/recording.hpp"
#include "midhmi/report/decoded_csv.hpp"

namespace midhmi::report {

/// The id of every plot the page can hold, in page order.
const std::vector<std::string>& plot_ids();

struct ReportOptions {
  std::string title = "midhmi decoding report";
  std::string recording_name = "recording";  ///< how the page names the recording (its file name)
  std::size_t max_points = 1600;             ///< per series in a time plot (downsampled beyond)
  std::size_t max_path_points = 1500;        ///< per trajectory
  std::size_t energy_panels = 16;            ///< moments in the sEMG energy map
  std::string decoded_name = "decoded";      ///< the legend's label of the main decoding's path
  double window_length_s = 0.075;            ///< the model's window, shown with the metrics
};

/// Another decoding of the same recording whose hand path the trajectory
/// plots draw beside the main one's (e.g. the other position estimator).
struct ComparedDecoding {
  std::string name;  ///< the legend's label, e.g. "ekf"
  DecodedSession decoded;
};

/// Checks that the decoding belongs to the recording: its classes share a
/// name with the recording's labels (when it has labels), and its times lie
/// within the recording's sEMG. InputError naming both files otherwise.
void check_matches(const io::Recording& recording, const DecodedSession& decoded, const ReportOptions& options);

/// The page, as text. `compared` decodings (each checked against the
/// recording) add their hand paths to the trajectory plots.
std::string build_report(const io::Recording& recording, const DecodedSession& decoded,
                         const eval::DecodeMetrics& metrics, const ReportOptions& options,
                         const std::vector<ComparedDecoding>& compared = {});

}  // namespace midhmi::report
