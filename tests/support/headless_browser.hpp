#pragma once
// A real browser for the tests of the pages midhmi serves: headless
// Chromium driven over the DevTools protocol on a pipe (its fds 3 and 4,
// --remote-debugging-pipe), so that a test can open a live page, let it
// run, and read what it shows. No network and no other package needed.
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace midhmi::test {

/// $MIDHMI_CHROMIUM, else chromium or chromium-browser on the PATH; empty when none.
std::string find_chromium();

/// One headless Chromium with a profile of its own, closed with the object.
class HeadlessBrowser {
 public:
  /// Starts `chromium` (its log to `dir`/chromium.err); std::runtime_error when it cannot.
  HeadlessBrowser(const std::string& chromium, const std::filesystem::path& dir);
  ~HeadlessBrowser();
  HeadlessBrowser(const HeadlessBrowser&) = delete;
  HeadlessBrowser& operator=(const HeadlessBrowser&) = delete;

  /// Opens `url` in a new tab, which later calls evaluate in.
  void open(const std::string& url);
  /// The value of a JavaScript expression in the open tab (by value).
  nlohmann::json evaluate(const std::string& expression);
  /// Evaluates `expression` every 50 ms until it is true or `timeout` passes
  /// (an expression that throws, on a page still loading, is not true yet); whether it became true.
  bool wait_for(const std::string& expression, std::chrono::milliseconds timeout);

 private:
  nlohmann::json call(const std::string& method, const nlohmann::json& params, bool in_tab);
  pid_t pid_ = -1;
  int to_browser_ = -1, from_browser_ = -1;
  long id_ = 0;
  std::string session_, buffer_;
};

}  // namespace midhmi::test
