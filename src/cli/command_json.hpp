#pragma once
// One Decoder output as a JSON line: the wire format of `midhmi serve`'s
// commands (docs/protocols.md, "Commands (JSON lines)"). Written by hand
// into a reused string, with the shortest numbers that read back exactly.
#include <optional>
#include <string>
#include <vector>

#include "midhmi/decoder.hpp"

namespace midhmi::cli {

struct CommandExtras {
  long concealed = 0;                ///< sEMG samples of the window that serve concealed (lost frames)
  std::optional<double> latency_s;   ///< its last sample's arrival to now (null for a hold)
};

/// Replaces `line` with the JSON object of `o` and a newline.
void format_command(std::string& line, const DecoderOutput& o, const std::vector<std::string>& classes, const CommandExtras& x);

}  // namespace midhmi::cli
