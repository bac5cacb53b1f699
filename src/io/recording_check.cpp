// The child-process check of a recording: fork, read in the child, report
// back through a pipe; the parent judges by the child's exit.
#include "midhmi/io/recording_check.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

#include "midhmi/core/error.hpp"
#include "midhmi/io/recording_file.hpp"

namespace midhmi::io {
namespace {

// The child's exit codes: the check passed, refused the file (InputError), or failed otherwise.
constexpr int kPassed = 0, kRefused = 3, kFailed = 4;

[[noreturn]] void child(int out, const std::function<void()>& check) {
  // No core file for a crash the parent reports anyway.
  const rlimit no_core{0, 0};
  ::setrlimit(RLIMIT_CORE, &no_core);
  // A crash ends the child by its signal, whoever handled it in the parent
  // (a sanitizer's handler would turn it into an exit code).
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) ::signal(sig, SIG_DFL);
  int code = kPassed;
  std::string message;
  try {
    check();
  } catch (const InputError& e) {
    code = kRefused, message = e.what();
  } catch (const std::exception& e) {
    code = kFailed, message = e.what();
  } catch (...) {
    code = kFailed, message = "an exception that is not a std::exception";
  }
  for (std::size_t done = 0; done < message.size();) {
    const ssize_t n = ::write(out, message.data() + done, message.size() - done);
    if (n <= 0) break;
    done += std::size_t(n);
  }
  ::_exit(code);  // no destructors, no atexit handlers, no stdio flush of the parent's buffers
}

std::string signal_name(int sig) {
  const char* d = ::sigdescr_np(sig);
  return "signal " + std::to_string(sig) + (d ? std::string(", ") + d : std::string());
}

}  // namespace

void check_in_child(const std::filesystem::path& path, const std::function<void()>& check, std::chrono::seconds timeout) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw Error(path.string() + ": cannot check the file in a child process: pipe: " + ::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]), ::close(fds[1]);
    throw Error(path.string() + ": cannot check the file in a child process: fork: " + ::strerror(errno));
  }
  if (pid == 0) {
    ::close(fds[0]);
    child(fds[1], check);
  }
  ::close(fds[1]);
  std::string message;
  bool timed_out = false;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {  // until the child closes its end (it exits), or the time is up
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int r = ::poll(&p, 1, int(std::min<long long>(left, 1000)));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) continue;
    char buf[4096];
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    message.append(buf, std::size_t(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  const std::string damaged = path.string() + ": the file is damaged: ";
  if (timed_out)
    throw InputError(damaged + "reading it took longer than " + std::to_string(timeout.count()) +
                     " s in a separate process, which was stopped (docs/recording-format.md, \"Damaged files\")");
  if (WIFSIGNALED(status))
    throw InputError(damaged + "reading it crashed a separate process (" + signal_name(WTERMSIG(status)) +
                     "): libhdf5 cannot read it safely (docs/recording-format.md, \"Damaged files\")");
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code == kPassed) return;
  if (code == kRefused) throw InputError(message);
  if (code == kFailed) throw Error(path.string() + ": checking the file in a separate process failed: " + message);
  // Any other end came from inside the reader (a sanitizer's report, an exit() in a library).
  throw InputError(damaged + "reading it ended a separate process with status " + std::to_string(code) +
                   " before it could say why (docs/recording-format.md, \"Damaged files\")");
}

void check_recording_in_child(const std::filesystem::path& path, std::chrono::seconds timeout) {
  check_in_child(path, [&] { (void)read_recording(path); }, timeout);
}

Recording read_untrusted_recording(const std::filesystem::path& path, std::vector<std::string>* warnings) {
  check_recording_in_child(path);
  return read_recording(path, warnings);
}

}  // namespace midhmi::io
