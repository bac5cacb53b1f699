#pragma once
// Which IMU CSV trials a command uses: files as given, folders expanded to
// their *.csv files in natural order, optionally every other one (`--half`),
// so that a model trained on one half is evaluated on the other.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "midhmi/pose/stationarity_detector.hpp"

namespace midhmi::cli {

/// half: "all", "odd" (the 1st, 3rd, ... in that order) or "even" (2nd, 4th, ...).
std::vector<std::filesystem::path> select_trials(const std::vector<std::string>& files_or_folders, const std::string& half,
                                                 const std::string& option);

/// The stationarity MLP of a model file as a detector (InputError naming
/// the file when it has no 'zupt' network).
std::unique_ptr<StationarityDetector> load_mlp_detector(const std::filesystem::path& model);

}  // namespace midhmi::cli
