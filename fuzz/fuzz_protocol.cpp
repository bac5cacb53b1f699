// online::GuidedProtocol::parse (a guided recording's protocol file) and
// the cues it gives: whatever the text, a protocol either is refused with
// an InputError or yields a cue sequence that adds up to its duration.
#include <cmath>
#include <string>

#include "fuzz_check.hpp"
#include "midhmi/core/error.hpp"
#include "midhmi/online/guided_protocol.hpp"

namespace online = midhmi::online;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const online::GuidedProtocol p = online::GuidedProtocol::parse(text, "fuzz.json");
    const auto classes = p.classes();
    FUZZ_CHECK(classes.size() == p.gestures.size() + 1);
    if (p.holds() > 2000) return 0;  // valid, but long to walk
    const auto cues = online::cue_sequence(p);
    double total = 0;
    for (const auto& c : cues) {
      FUZZ_CHECK(c.label >= 0 && std::size_t(c.label) < classes.size());
      FUZZ_CHECK(c.duration_s > 0);
      total += c.duration_s;
    }
    FUZZ_CHECK(std::abs(total - p.duration_s()) <= 1e-6 * std::max(1.0, total));
    // What a recording's notes keep parses back to the same protocol.
    const online::GuidedProtocol q = online::GuidedProtocol::parse(p.to_json(), "notes");
    FUZZ_CHECK(q.gestures == p.gestures && q.repetitions == p.repetitions && q.rest == p.rest);
  } catch (const midhmi::InputError&) {
  }
  return 0;
}
