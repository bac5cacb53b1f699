#include "headless_browser.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <stdexcept>
#include <thread>
#include <vector>

namespace midhmi::test {

std::string find_chromium() {
  if (const char* env = std::getenv("MIDHMI_CHROMIUM"); env && *env) return env;
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  for (const char* name : {"chromium", "chromium-browser"}) {
    std::size_t from = 0;
    while (from <= dirs.size()) {
      const std::size_t to = std::min(dirs.find(':', from), dirs.size());
      const auto candidate = std::filesystem::path(dirs.substr(from, to - from)) / name;
      if (!candidate.parent_path().empty() && ::access(candidate.c_str(), X_OK) == 0) return candidate.string();
      from = to + 1;
    }
  }
  return {};
}

HeadlessBrowser::HeadlessBrowser(const std::string& chromium, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  int commands[2], replies[2];
  if (::pipe(commands) != 0 || ::pipe(replies) != 0) throw std::runtime_error("pipe failed");
  const std::string profile = "--user-data-dir=" + (dir / "profile").string();
  const std::string err = (dir / "chromium.err").string();
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    // The DevTools pipe is fds 3 (commands in) and 4 (replies out).
    const int in = ::dup(commands[0]), out = ::dup(replies[1]);
    ::dup2(in, 3);
    ::dup2(out, 4);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (e >= 0) {
      ::dup2(e, 1);
      ::dup2(e, 2);
    }
    for (int fd = 5; fd < 1024; ++fd) ::close(fd);
    std::vector<const char*> argv = {chromium.c_str(), "--headless", "--disable-gpu", "--no-sandbox", "--no-first-run",
                                     "--remote-debugging-pipe", profile.c_str(), "about:blank", nullptr};
    ::execv(chromium.c_str(), const_cast<char* const*>(argv.data()));
    ::_exit(127);
  }
  ::close(commands[0]);
  ::close(replies[1]);
  to_browser_ = commands[1];
  from_browser_ = replies[0];
}

HeadlessBrowser::~HeadlessBrowser() {
  if (to_browser_ >= 0) ::close(to_browser_);
  if (from_browser_ >= 0) ::close(from_browser_);
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
}

nlohmann::json HeadlessBrowser::call(const std::string& method, const nlohmann::json& params, bool in_tab) {
  nlohmann::json msg = {{"id", ++id_}, {"method", method}, {"params", params}};
  if (in_tab) msg["sessionId"] = session_;
  std::string text = msg.dump();
  text.push_back('\0');
  for (std::size_t at = 0; at < text.size();) {
    const ssize_t n = ::write(to_browser_, text.data() + at, text.size() - at);
    if (n <= 0) throw std::runtime_error("the browser closed its DevTools pipe (see chromium.err)");
    at += std::size_t(n);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  for (;;) {
    std::size_t end;
    while ((end = buffer_.find('\0')) != std::string::npos) {
      const nlohmann::json reply = nlohmann::json::parse(buffer_.substr(0, end));
      buffer_.erase(0, end + 1);
      if (reply.value("id", -1L) != id_) continue;  // an event, or an older reply
      if (reply.contains("error")) throw std::runtime_error(method + ": " + reply["error"].dump());
      return reply["result"];
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) throw std::runtime_error(method + ": no reply from the browser in 60 s");
    pollfd p{from_browser_, POLLIN, 0};
    if (::poll(&p, 1, int(left)) <= 0) continue;
    char chunk[65536];
    const ssize_t n = ::read(from_browser_, chunk, sizeof chunk);
    if (n <= 0) throw std::runtime_error("the browser closed its DevTools pipe (see chromium.err)");
    buffer_.append(chunk, std::size_t(n));
  }
}

void HeadlessBrowser::open(const std::string& url) {
  const std::string target = call("Target.createTarget", {{"url", url}}, false)["targetId"];
  session_ = call("Target.attachToTarget", {{"targetId", target}, {"flatten", true}}, false)["sessionId"];
}

nlohmann::json HeadlessBrowser::evaluate(const std::string& expression) {
  const nlohmann::json r = call("Runtime.evaluate", {{"expression", expression}, {"returnByValue", true}}, true);
  if (r.contains("exceptionDetails")) throw std::runtime_error(expression + ": " + r["exceptionDetails"].dump());
  return r["result"].value("value", nlohmann::json());
}

bool HeadlessBrowser::wait_for(const std::string& expression, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    try {
      if (evaluate("Boolean(" + expression + ")") == true) return true;
    } catch (const std::runtime_error&) {
      // The page is still loading (no body yet): not true yet.
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

}  // namespace midhmi::test
