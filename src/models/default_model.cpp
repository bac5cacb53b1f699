#include "midhmi/models/default_model.hpp"

#include <cstdlib>
#include <string>
#include <vector>

#include "midhmi/core/error.hpp"

namespace midhmi::models {

std::filesystem::path default_model_for(int channels) {
  std::string name;
  if (channels == 64) name = "default-midhmi.safetensors";
  else if (channels == 8) name = "default-myo.safetensors";
  else throw InputError("no default model for " + std::to_string(channels) + " sEMG channels (there are 64 and 8): give --model");
  return shipped_file("models", name, "default model " + name);
}

std::filesystem::path shipped_file(const std::string& folder, const std::string& name, const std::string& what) {
  // $MIDHMI_MODELS, then beside an installed program (bin/../share/midhmi/<folder>),
  // then the configured install prefix, then the source tree of this build.
  std::vector<std::filesystem::path> places;
  if (const char* env = std::getenv("MIDHMI_MODELS"); env && folder == "models") places.emplace_back(env);
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) places.push_back(exe.parent_path().parent_path() / "share" / "midhmi" / folder);
  places.emplace_back(std::filesystem::path(MIDHMI_INSTALL_DATADIR) / folder);
  places.emplace_back(std::filesystem::path(MIDHMI_SOURCE_DIR) / folder);
  std::string looked;
  for (const auto& p : places) {
    if (std::filesystem::exists(p / name)) return p / name;
    looked += (looked.empty() ? "" : ", ") + p.string();
  }
  throw InputError(what + " not found (looked in " + looked + ")" + (folder == "models" ? ": give --model" : ""));
}

}  // namespace midhmi::models
