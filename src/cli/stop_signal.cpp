#include "stop_signal.hpp"

#include <csignal>

namespace midhmi::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void midhmi_cli_on_stop_signal(int) { g_stop = true; }

}  // namespace

const std::atomic<bool>& stop_requested() { return g_stop; }

void stop_on_signals() {
  std::signal(SIGINT, midhmi_cli_on_stop_signal);
  std::signal(SIGTERM, midhmi_cli_on_stop_signal);
}

}  // namespace midhmi::cli
