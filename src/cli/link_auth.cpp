#include "link_auth.hpp"

namespace midhmi::cli {

void add_key_options(Args& args, const std::vector<std::string>& options) {
  args.option("key", "FILE",
              "authenticate every link with this key file (midhmi keygen; owner-only permissions): frames are signed with "
              "HMAC-SHA-256 and a counter, and a link with a key takes nothing else");
  for (const auto& o : options) args.option(o + "-key", "FILE", "the --" + o + " link's own key file, instead of --key's");
}

std::optional<LinkKey> link_key(const Args& args, const std::string& option) {
  if (auto own = args.get_optional(option + "-key")) return read_key_file(*own);
  if (auto all = args.get_optional("key")) return read_key_file(*all);
  return std::nullopt;
}

}  // namespace midhmi::cli
