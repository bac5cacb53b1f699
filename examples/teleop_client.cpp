// A teleoperation client of `midhmi serve`: connects to its commands URL,
// reads the JSON lines (docs/protocols.md, "Commands (JSON lines)") and
// prints what a robot controller would act on.
//
//   midhmi serve ... --commands tcp-listen://127.0.0.1:7100 [--key link.key]
//   example_teleop_client tcp://127.0.0.1:7100 [COUNT] [--key link.key]
//
// With --key, the client takes only commands in authenticated frames that
// verify with that key (docs/protocols.md, "Authenticated links"): a
// command forged, replayed or sent by anyone else is dropped and counted,
// never acted on.
//
// A real controller would send robot_position / robot_orientation to the
// arm and grip_force to the gripper, and stop moving whenever valid is false.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "midhmi/core/error.hpp"
#include "midhmi/core/link_key.hpp"
#include "midhmi/drivers/auth_verifier.hpp"
#include "midhmi/online/command_json.hpp"
#include "midhmi/online/command_reader.hpp"

namespace auth = midhmi::drivers::auth;

namespace {

// Prints one command; false when it is not one (the reason on stderr).
bool show(const std::string& line) {
  midhmi::online::Command c;
  try {
    c = midhmi::online::parse_command(line);  // the documented JSON-lines format (docs/protocols.md)
  } catch (const midhmi::InputError& e) {
    std::cerr << "not a command: " << e.what() << "\n";
    return false;
  }
  const Eigen::Vector3d& p = c.robot_position;
  std::printf("t=%.3f %-5s %-3s grip=%5.1f N  robot p=(%+.3f %+.3f %+.3f)%s%s\n", c.t, c.valid ? "valid" : "HOLD",
              c.gesture.c_str(), c.grip_force, p.x(), p.y(), p.z(), c.valid ? "" : "  reason=", c.valid ? "" : c.reason.c_str());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> positional;
  std::optional<std::string> key_file;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--key") == 0 && i + 1 < argc) key_file = argv[++i];
    else positional.emplace_back(argv[i]);
  }
  if (positional.empty() || positional.size() > 2) {
    std::cerr << "usage: " << argv[0] << " tcp://HOST:PORT [COUNT] [--key FILE]\n";
    return 2;
  }
  const long count = positional.size() == 2 ? std::strtol(positional[1].c_str(), nullptr, 10) : 0;  // 0: until interrupted
  try {
    // A TCP source reconnects by itself when serve restarts. With a key, the
    // reader's anti-replay window lasts as long as this program.
    std::optional<midhmi::LinkKey> key;
    if (key_file) key = midhmi::read_key_file(*key_file);
    midhmi::online::CommandReader reader(positional[0], key);
    long seen = 0;
    while (count == 0 || seen < count) {
      reader.read(std::chrono::milliseconds(500), [&](std::string_view line) {
        if ((count == 0 || seen < count) && show(std::string(line))) ++seen;
      });
    }
    if (key_file) {
      const auth::VerifierCounters c = reader.auth_counters();
      std::cerr << "commands verified " << c.accepted << ", rejected " << c.rejected() << " (bad tag " << c.bad_tag << ", replayed "
                << c.replayed << ", other link " << c.wrong_link << ", unauthenticated " << c.unauthenticated << ")\n";
    }
  } catch (const midhmi::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
