#include "trial_selection.hpp"

#include <algorithm>

#include "midhmi/core/error.hpp"
#include "midhmi/models/model_file.hpp"

namespace midhmi::cli {

namespace fs = std::filesystem;

std::vector<fs::path> select_trials(const std::vector<std::string>& items, const std::string& half, const std::string& option) {
  std::vector<fs::path> all;
  for (const auto& item : items) {
    std::error_code ec;
    if (fs::is_directory(item, ec)) {
      std::vector<fs::path> found;
      for (const auto& e : fs::directory_iterator(item))
        if (e.is_regular_file() && e.path().extension() == ".csv") found.push_back(e.path());
      if (found.empty()) throw InputError(option + " " + item + ": the folder holds no .csv trials");
      std::sort(found.begin(), found.end());
      all.insert(all.end(), found.begin(), found.end());
    } else if (fs::exists(item, ec)) {
      all.emplace_back(item);
    } else {
      throw InputError(option + " " + item + ": no such file or folder");
    }
  }
  if (half == "all") return all;
  std::vector<fs::path> out;
  const std::size_t first = half == "odd" ? 0 : 1;
  for (std::size_t i = first; i < all.size(); i += 2) out.push_back(all[i]);
  if (out.empty()) throw InputError(option + ": no trial in the " + half + " half");
  return out;
}

std::unique_ptr<StationarityDetector> load_mlp_detector(const fs::path& model) {
  auto m = models::Model<float>::load(model);
  auto mlp = m.take_zupt();
  if (!mlp) throw InputError(model.string() + ": no stationarity MLP (network 'zupt') in the model file");
  return mlp;
}

}  // namespace midhmi::cli
