#pragma once
// Scores per recording in the metrics files (docs/training.md), one naming
// for the networks and the baselines: a recording is listed by its file
// name, as the model file's provenance names it, so that a metrics file
// does not carry the folders of the machine that wrote it.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "midhmi/train/dataset.hpp"

namespace midhmi::train {

/// The name a metrics file lists recording `source` under: its file name.
std::string recording_key(const std::string& source);

/// {recording_key(source): {"CA", "windows"}} over `windows`, from each
/// window's true and predicted class.
nlohmann::json per_recording_ca(const std::vector<WindowRef>& windows, const std::vector<int>& truth,
                                const std::vector<int>& predicted);

}  // namespace midhmi::train
