#include "console_options.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sys/stat.h>

#include "args.hpp"
#include "midhmi/core/error.hpp"
#include "midhmi/transport/endpoint.hpp"

namespace midhmi::cli {

void add_console_options(Args& args, const std::string& help) {
  args.option("console", "HOST:PORT", help + " (docs/console.md); loopback unless a token guards it, e.g. 127.0.0.1:8080")
      .option("console-token-file", "FILE",
              "the console's token, one line, in a file only its owner may read (default off the loopback: derived from --key, "
              "else made at random and printed)");
}

namespace {

// A token, like a key, never comes from the command line, where every user
// of the machine can read it.
std::string read_token_file(const std::string& path) {
  struct stat st{};
  if (::stat(path.c_str(), &st) != 0) throw InputError(path + ": no such token file");
  if (st.st_mode & 077) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%03o", unsigned(st.st_mode & 0777));
    throw InputError(path + ": the token file may be read by others (mode " + mode + "); chmod 600 it");
  }
  std::ifstream f(path);
  std::string token;
  std::getline(f, token);
  while (!token.empty() && (token.back() == '\r' || token.back() == ' ')) token.pop_back();
  if (token.size() < 16) throw InputError(path + ": the token must be at least 16 characters");
  for (char c : token)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_'))
      throw InputError(path + ": the token may hold letters, digits, '-' and '_' only (it travels in a URL)");
  return token;
}

}  // namespace

std::unique_ptr<online::Console> open_console(const Args& args, const std::string& command, online::ConsoleSetup setup,
                                              const std::optional<LinkKey>& key) {
  const auto bind = args.get_optional("console");
  if (!bind) {
    if (args.has("console-token-file")) throw UsageError("--console-token-file needs --console");
    return nullptr;
  }
  online::ConsoleOptions o;
  o.bind = *bind;
  std::unique_ptr<online::Console> console;
  try {
    if (auto file = args.get_optional("console-token-file")) o.token = read_token_file(*file);
    else if (online::console_needs_token(o.bind)) o.token = key ? online::console_token_from_key(*key) : online::random_console_token();
    console = std::make_unique<online::Console>(std::move(setup), o);
  } catch (const ConfigError& e) {
    throw UsageError(std::string("--console: ") + e.what());
  }
  std::cerr << "midhmi " << command << ": console at " << console->url() << "\n";
  return console;
}

}  // namespace midhmi::cli
