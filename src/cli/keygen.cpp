// midhmi keygen: a new key file for authenticated links (docs/protocols.md,
// "Key file"): 32 random bytes, mode 0600, never over an existing file.
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "midhmi/core/link_key.hpp"

namespace midhmi::cli {

int run_keygen(int argc, char** argv) {
  Args args("keygen",
            "Writes a new key for authenticated links (midhmi serve --key, midhmi replay --key) to a file that only its "
            "owner may read. Copy it to each device of the link over a channel you trust; a new key per session limits "
            "what a captured session can be replayed into.");
  args.required("out", "FILE", "the key file to create (never overwritten)");
  if (!args.parse(argc, argv, std::cout)) return 0;
  write_key_file(args.get("out"), LinkKey::generate());
  std::cerr << "midhmi keygen: wrote " << args.get("out") << " (mode 0600)\n";
  return 0;
}

}  // namespace midhmi::cli
