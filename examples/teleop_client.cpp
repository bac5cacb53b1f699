// A teleoperation client of `midhmi serve`: connects to its commands URL,
// reads the JSON lines (docs/protocols.md, "Commands (JSON lines)") and
// prints what a robot controller would act on.
//
//   midhmi serve ... --commands tcp-listen://127.0.0.1:7100
//   example_teleop_client tcp://127.0.0.1:7100 [COUNT]
//
// A real controller would send robot_position / robot_orientation to the
// arm and grip_force to the gripper, and stop moving whenever valid is false.
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "midhmi/core/error.hpp"
#include "midhmi/transport/byte_stream.hpp"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::cerr << "usage: " << argv[0] << " tcp://HOST:PORT [COUNT]\n";
    return 2;
  }
  const long count = argc == 3 ? std::strtol(argv[2], nullptr, 10) : 0;  // 0: until interrupted
  try {
    // A TCP source reconnects by itself when serve restarts.
    auto source = midhmi::transport::open_source(midhmi::transport::Endpoint::parse(argv[1]));
    std::vector<std::uint8_t> buffer(1 << 14);
    std::string pending;
    long seen = 0;
    while (count == 0 || seen < count) {
      const std::size_t n = source->read(buffer, std::chrono::milliseconds(500));
      pending.append(reinterpret_cast<const char*>(buffer.data()), n);
      std::size_t end;
      while ((end = pending.find('\n')) != std::string::npos && (count == 0 || seen < count)) {
        const std::string line = pending.substr(0, end);
        pending.erase(0, end + 1);
        const auto c = nlohmann::json::parse(line, nullptr, false);
        if (c.is_discarded()) {
          std::cerr << "not a JSON line: " << line << "\n";
          continue;
        }
        ++seen;
        const auto& p = c["robot_position"];
        std::printf("t=%.3f %-5s %-3s grip=%5.1f N  robot p=(%+.3f %+.3f %+.3f)%s%s\n", c["t"].get<double>(),
                    c["valid"].get<bool>() ? "valid" : "HOLD", c["gesture"].get<std::string>().c_str(),
                    c["grip_force"].get<double>(), p[0].get<double>(), p[1].get<double>(), p[2].get<double>(),
                    c["valid"].get<bool>() ? "" : "  reason=", c["valid"].get<bool>() ? "" : c["reason"].get<std::string>().c_str());
      }
    }
  } catch (const midhmi::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  } catch (const nlohmann::json::exception& e) {
    std::cerr << "error: a command lacks a field: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
