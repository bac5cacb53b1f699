// midhmi console: the operator's console (docs/console.md) of a serve that
// runs elsewhere, read from its commands link: the page shows the gesture,
// the probabilities, the grip and the paths (no sEMG energy, no link
// figures: the commands carry neither).
#include <atomic>
#include <chrono>
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "console_options.hpp"
#include "stop_signal.hpp"
#include "link_auth.hpp"
#include "midhmi/online/command_json.hpp"
#include "midhmi/online/command_reader.hpp"
#include "midhmi/online/console.hpp"

namespace midhmi::cli {
int run_console(int argc, char** argv) {
  Args args("console",
            "The operator's console of a running `midhmi serve`: reads its commands link (JSON lines, verified with the "
            "link's key when given) and serves the live page. serve --console shows more (the sEMG energy map, the links).");
  args.required("commands", "URL", "serve's commands: tcp://HOST:PORT for a tcp-listen:// commands URL, udp://, file://")
      .option("duration", "SECONDS", "stop after this long (0: no limit)", "0");
  add_console_options(args, "where the page is served");
  add_key_options(args, {"commands"});
  args.epilog(
      "Example, beside `midhmi serve ... --commands tcp-listen://127.0.0.1:7100`:\n"
      "  midhmi console --commands tcp://127.0.0.1:7100 --console 127.0.0.1:8080\n"
      "then open the address it prints. Stops at --duration, SIGINT or SIGTERM, or at the end of a file.");
  if (!args.parse(argc, argv, std::cout)) return 0;
  if (!args.has("console")) throw UsageError("give --console HOST:PORT, where the page is served");
  const double duration = args.get_double("duration");
  if (!(duration >= 0)) throw UsageError("--duration must not be negative");

  const std::optional<LinkKey> key = link_key(args, "commands");
  online::CommandReader reader(args.get("commands"), key);
  online::ConsoleSetup setup;
  setup.mode = online::ConsoleMode::commands;
  setup.source = args.get("commands");
  std::unique_ptr<online::Console> console = open_console(args, "console", std::move(setup), key);
  stop_on_signals();
  long lines = 0, bad = 0;
  const auto start = std::chrono::steady_clock::now();
  const auto take = [&](std::string_view line) {
    try {
      (void)online::parse_command(line);  // only commands reach the page
    } catch (const InputError& e) {
      if (bad++ < 5) std::cerr << "midhmi console: warning: not a command: " << e.what() << "\n";
      return;
    }
    console->publish_command(line);
    ++lines;
  };
  while (!stop_requested()) {
    if (!reader.read(std::chrono::milliseconds(100), take)) break;
    if (duration > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= duration) break;
  }
  const auto c = console->counters();
  std::cerr << "midhmi console: commands=" << lines << " not_commands=" << bad << " rejected=" << reader.auth_counters().rejected()
            << " requests=" << c.requests << " refused=" << c.refused << " events=" << c.events << "\n";
  return 0;
}

}  // namespace midhmi::cli
