// The verifier of authenticated links. Input: 1 byte of options (content,
// anti-replay window), 2 bytes of chunk sizes, then the bytes. As a stream,
// chunking must not change the result and every byte is accounted for; the
// same bytes cut into datagrams (by the chunk sizes) give one verdict per
// datagram. In both, no counter is ever accepted twice. The seeds are
// frames signed with the key used here (fuzz_seeds), so that mutations
// start from frames that verify.
#include <set>
#include <vector>

#include "fuzz_check.hpp"
#include "midhmi/core/error.hpp"
#include "midhmi/drivers/auth_verifier.hpp"

namespace auth = midhmi::drivers::auth;

namespace {

const midhmi::LinkKey& fuzz_key() {
  static const midhmi::LinkKey key = [] {
    std::vector<std::uint8_t> k(32);
    for (std::size_t i = 0; i < k.size(); ++i) k[i] = std::uint8_t(i);  // the key of the test vectors
    return midhmi::LinkKey(k);
  }();
  return key;
}

struct Record {
  std::vector<std::vector<std::uint8_t>> payloads;
  std::vector<std::uint64_t> counters;
  std::set<std::uint64_t> seen;
  std::size_t bytes = 0;
  void operator()(const auth::VerifiedFrame& f) {
    FUZZ_CHECK(!f.payload.empty());
    FUZZ_CHECK(seen.insert(f.counter).second);  // never the same counter twice
    payloads.emplace_back(f.payload.begin(), f.payload.end());
    counters.push_back(f.counter);
    bytes += f.payload.size() + auth::kOverhead;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 3) return 0;
  const auth::Content content = auth::Content(1 + (data[0] & 3));
  const std::size_t window = 1 + ((data[0] >> 2) % 64);
  const std::uint32_t link = content == auth::Content::armband      ? auth::links::emg
                             : content == auth::Content::lpbus      ? auth::links::hand_imu
                             : content == auth::Content::json_lines ? auth::links::commands
                                                                    : auth::links::myo_bridge;
  const auth::VerifierOptions options{.link = link, .content = content, .replay_window = window};
  const std::span<const std::uint8_t> sizes(data + 1, 2), stream(data + 3, size - 3);
  try {
    auth::Verifier whole(fuzz_key(), options), pieces(fuzz_key(), options);
    Record a, b;
    midhmi::fuzz::feed_whole_and_in_pieces(stream, sizes, whole, a, pieces, b);
    FUZZ_CHECK(whole.counters() == pieces.counters());
    FUZZ_CHECK(a.payloads == b.payloads && a.counters == b.counters);
    const auth::VerifierCounters c = whole.counters();
    FUZZ_CHECK(c.accepted == a.payloads.size());
    FUZZ_CHECK(a.bytes + c.bytes_skipped == stream.size());
    FUZZ_CHECK(whole.buffered() == 0);
    if (window == 1)  // a byte stream link: counters only go up
      for (std::size_t i = 1; i < a.counters.size(); ++i) FUZZ_CHECK(a.counters[i] > a.counters[i - 1]);

    auth::Verifier datagrams(fuzz_key(), options);
    Record d;
    std::size_t count = 0;
    midhmi::fuzz::feed_in_pieces(stream, sizes, [&](std::span<const std::uint8_t> p) {
      ++count;
      datagrams.feed_datagram(p, d);
    });
    const auth::VerifierCounters dc = datagrams.counters();
    FUZZ_CHECK(dc.accepted == d.payloads.size());
    // One verdict per datagram, but a datagram of plain frames counts each of them.
    FUZZ_CHECK(dc.accepted + dc.rejected() - dc.unauthenticated <= count);
    FUZZ_CHECK(dc.accepted + dc.rejected() >= count);
    FUZZ_CHECK(d.bytes + dc.bytes_skipped == stream.size());
  } catch (const midhmi::Error&) {
  }
  return 0;
}
