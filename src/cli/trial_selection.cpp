#include "trial_selection.hpp"

#include "input_files.hpp"
#include "midhmi/core/error.hpp"
#include "midhmi/models/model_file.hpp"

namespace midhmi::cli {

namespace fs = std::filesystem;

std::vector<fs::path> select_trials(const std::vector<std::string>& items, const std::string& half, const std::string& option) {
  const std::vector<fs::path> all = expand_inputs(items, {".csv"}, ".csv trials", option);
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
