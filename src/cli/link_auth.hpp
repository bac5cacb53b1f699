#pragma once
// The keys of the authenticated links on the command line of `midhmi serve`
// and `midhmi replay` (docs/protocols.md, "Authenticated links"): --key FILE
// for every link, --emg-key, --hand-imu-key, --forearm-imu-key,
// --commands-key for one of them.
#include <optional>
#include <string>
#include <vector>

#include "args.hpp"
#include "midhmi/core/link_key.hpp"

namespace midhmi::cli {

/// Adds --key and --<option>-key for each of `options` (e.g. "emg", "hand-imu").
void add_key_options(Args& args, const std::vector<std::string>& options);
/// The key of one link: its own --<option>-key file, else --key's, else none (plain).
std::optional<LinkKey> link_key(const Args& args, const std::string& option);

}  // namespace midhmi::cli
