#include "input_files.hpp"

#include <algorithm>

#include "midhmi/core/error.hpp"
#include "midhmi/core/natural_order.hpp"

namespace midhmi::cli {

namespace fs = std::filesystem;

std::vector<fs::path> expand_inputs(const std::vector<std::string>& items, const std::vector<std::string>& extensions,
                                    const std::string& kind, const std::string& option) {
  std::vector<fs::path> out;
  for (const auto& item : items) {
    std::error_code ec;
    if (fs::is_directory(item, ec)) {
      std::vector<fs::path> found;
      for (const auto& e : fs::directory_iterator(item))
        if (e.is_regular_file() && std::find(extensions.begin(), extensions.end(), e.path().extension().string()) != extensions.end())
          found.push_back(e.path());
      if (found.empty()) throw InputError(option + " " + item + ": the folder holds no " + kind);
      std::sort(found.begin(), found.end(), [](const fs::path& a, const fs::path& b) { return natural_less(a.string(), b.string()); });
      out.insert(out.end(), found.begin(), found.end());
    } else if (fs::exists(item, ec)) {
      out.emplace_back(item);
    } else {
      throw InputError(option + " " + item + ": no such file or folder");
    }
  }
  return out;
}

}  // namespace midhmi::cli
