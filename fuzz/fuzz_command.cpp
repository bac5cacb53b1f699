// online::parse_command, the commands link's reader (what `midhmi console`
// and a robot-side client take from the network): whatever the line, it is
// a command or an InputError, never a crash or another exception.
#include <string_view>

#include "fuzz_check.hpp"
#include "midhmi/core/error.hpp"
#include "midhmi/online/command_json.hpp"

namespace online = midhmi::online;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view line(reinterpret_cast<const char*>(data), size);
  try {
    const online::Command c = online::parse_command(line);
    FUZZ_CHECK(c.probabilities.size() <= size);
  } catch (const midhmi::InputError&) {
  }
  return 0;
}
