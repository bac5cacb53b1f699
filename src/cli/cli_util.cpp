#include "cli_util.hpp"

#include <charconv>
#include <vector>

#include "args.hpp"
#include "midhmi/core/error.hpp"

namespace midhmi::cli {

Quatd parse_quaternion(const std::string& text, const std::string& what) {
  std::vector<double> v;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t comma = text.find(',', start);
    if (comma == std::string::npos) comma = text.size();
    double d = 0;
    const char* b = text.data() + start;
    const char* e = text.data() + comma;
    auto [p, ec] = std::from_chars(b, e, d);
    if (ec != std::errc() || p != e) throw UsageError(what + ": '" + text + "' is not four numbers w,x,y,z");
    v.push_back(d);
    start = comma + 1;
  }
  if (v.size() != 4) throw UsageError(what + ": '" + text + "' is not four numbers w,x,y,z");
  auto q = Quatd::try_from_wxyz(v[0], v[1], v[2], v[3]);
  if (!q) throw UsageError(what + ": '" + text + "' is not a valid quaternion (zero norm or not finite)");
  return *q;
}

OutputFile::OutputFile(const std::string& path) {
  if (path == "-") {
    to_stdout_ = true;
    return;
  }
  path_ = path;
  // A device or a pipe (/dev/null, a FIFO a reader waits on) is written as
  // it is: renaming a temporary file onto it would replace it.
  std::error_code ec;
  const auto st = std::filesystem::status(path_, ec);
  direct_ = !ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st) && !std::filesystem::is_directory(st);
  if (direct_) {
    file_.open(path_, std::ios::binary);
  } else {
    temp_ = path_;
    temp_ += ".partial";
    file_.open(temp_, std::ios::binary | std::ios::trunc);
  }
  if (!file_) throw Error(path + ": cannot open for writing");
}

OutputFile::~OutputFile() {
  if (!to_stdout_ && !direct_ && !committed_) {
    file_.close();
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void OutputFile::commit() {
  if (to_stdout_) {
    std::cout.flush();
    return;
  }
  file_.close();
  if (!file_) throw Error(path_.string() + ": write failed");
  if (!direct_) std::filesystem::rename(temp_, path_);
  committed_ = true;
}

}  // namespace midhmi::cli
