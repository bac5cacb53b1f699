#include "midhmi/train/per_recording.hpp"

#include <filesystem>
#include <map>

namespace midhmi::train {

std::string recording_key(const std::string& source) { return std::filesystem::path(source).filename().string(); }

nlohmann::json per_recording_ca(const std::vector<WindowRef>& windows, const std::vector<int>& truth,
                                const std::vector<int>& predicted) {
  std::map<std::string, std::pair<long, long>> right_total;
  for (std::size_t i = 0; i < windows.size(); ++i) {
    auto& rt = right_total[recording_key(windows[i].session->source)];
    rt.first += truth[i] == predicted[i];
    ++rt.second;
  }
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [key, rt] : right_total) out[key] = {{"CA", double(rt.first) / double(rt.second)}, {"windows", rt.second}};
  return out;
}

}  // namespace midhmi::train
