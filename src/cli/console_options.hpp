#pragma once
// The operator's console on a command line (docs/console.md): --console
// ADDR and its token, shared by serve, console and record.
#include <memory>
#include <optional>
#include <string>

#include "midhmi/core/link_key.hpp"
#include "midhmi/online/console.hpp"

namespace midhmi::cli {

class Args;

/// Adds --console ADDR (with `help` saying what it shows) and --console-token-file.
void add_console_options(Args& args, const std::string& help);
/// The console --console asks for, or none. Off the loopback its token is
/// --console-token-file's, else derived from `key` (the links' --key),
/// else made at random; the page's address (with the token) is printed on
/// stderr as "<command>: console at URL".
std::unique_ptr<online::Console> open_console(const Args& args, const std::string& command, online::ConsoleSetup setup,
                                              const std::optional<LinkKey>& key);

}  // namespace midhmi::cli
