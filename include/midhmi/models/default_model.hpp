#pragma once
// The shipped default models (docs/models.md): models/default-midhmi.safetensors
// (64 channels, simulated subjects) and models/default-myo.safetensors (8
// channels). Looked for in $MIDHMI_MODELS, beside an installed program
// (bin/../share/midhmi/models), in the install prefix, then in the source tree.
#include <filesystem>
#include <string>

namespace midhmi::models {

/// The default model for a recording with this many sEMG channels (64 or
/// 8); InputError naming where it looked when there is none.
std::filesystem::path default_model_for(int emg_channels);

/// A file shipped with midhmi in `folder` ("models", "protocols"): looked
/// for in $MIDHMI_MODELS (models only), beside an installed program
/// (bin/../share/midhmi/FOLDER), in the install prefix, then in the
/// source tree; InputError naming `what` and where it looked when absent.
std::filesystem::path shipped_file(const std::string& folder, const std::string& name, const std::string& what);

}  // namespace midhmi::models
