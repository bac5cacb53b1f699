#pragma once
// SIGINT and SIGTERM for the long-running commands (serve, console,
// record): a flag they poll, so that each ends cleanly (flushes, closes its
// files, prints its summary) instead of dying mid-write.
#include <atomic>

namespace midhmi::cli {

/// Set once SIGINT or SIGTERM has arrived after stop_on_signals().
const std::atomic<bool>& stop_requested();
/// Installs the handlers that set it.
void stop_on_signals();

}  // namespace midhmi::cli
