#pragma once
// A confusion matrix drawn twice side by side: the counts, and each row
// normalised to the share of that true class (what a class's recall and
// its confusions are, whatever its size). Cells are shaded by the share.
#include <string>
#include <vector>

namespace midhmi::report {

/// Rows normalised to sum to 1; a row with no count stays all NaN (no
/// window of that class: its shares are unknown, not zero).
std::vector<std::vector<double>> row_normalised(const std::vector<std::vector<long>>& counts);

/// The <svg id=...>: rows are the true class, columns the decoded one.
/// ConfigError when `counts` is not classes x classes.
std::string confusion_plot(const std::string& id, const std::string& title, const std::vector<std::string>& classes,
                           const std::vector<std::vector<long>>& counts);

}  // namespace midhmi::report
