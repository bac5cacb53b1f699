// The verifier of authenticated links and the session challenge. Input:
// 1 byte of session options (bit 0: a challenged link in the fuzz session,
// else announced sessions; bit 1: a freshness bound of 1 s around a fixed
// clock), 1 byte of options (content, anti-replay window), 2 bytes of chunk
// sizes, then the bytes; their first 20 also go to Challenge::decode, which
// must refuse them or give a challenge that encodes back to them. As a stream,
// chunking must not change the result and every byte is accounted for; the
// same bytes cut into datagrams (by the chunk sizes) give one verdict per
// datagram. In both, no counter is ever accepted twice. The seeds are
// frames signed with the key used here (fuzz_seeds), so that mutations
// start from frames that verify.
#include <algorithm>
#include <set>
#include <vector>

#include "fuzz_check.hpp"
#include "midhmi/core/error.hpp"
#include "midhmi/drivers/auth_verifier.hpp"

namespace auth = midhmi::drivers::auth;

namespace {

constexpr std::uint64_t kFuzzSession = 0x1122334455667788;  // the session of the seeds (and the test vectors)
std::uint64_t fixed_clock() { return 1'000'000; }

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
  if (size < 4) return 0;
  const bool challenged = data[0] & 1, fresh = data[0] & 2;
  ++data, --size;
  if (size >= 3 + auth::Challenge::kSize) {
    try {
      const auth::Challenge c = auth::Challenge::decode(std::span(data + 3, auth::Challenge::kSize));
      FUZZ_CHECK(c.session != 0);
      const auto back = c.encode();
      FUZZ_CHECK(std::equal(back.begin(), back.end(), data + 3));
    } catch (const midhmi::InputError&) {
    }
  }
  const auth::Content content = auth::Content(1 + (data[0] & 3));
  const std::size_t window = 1 + ((data[0] >> 2) % 64);
  const std::uint32_t link = content == auth::Content::armband      ? auth::links::emg
                             : content == auth::Content::lpbus      ? auth::links::hand_imu
                             : content == auth::Content::json_lines ? auth::links::commands
                                                                    : auth::links::myo_bridge;
  using S = auth::VerifierOptions::Sessions;
  const auth::VerifierOptions options{.link = link,
                                      .content = content,
                                      .replay_window = window,
                                      .sessions = challenged ? S::challenged : S::announced,
                                      .freshness_us = fresh ? 1'000'000u : 0u,
                                      .clock_us = fixed_clock};
  const auto begin = [&](auth::Verifier& v) {
    if (challenged) v.begin_session(kFuzzSession);
  };
  const std::span<const std::uint8_t> sizes(data + 1, 2), stream(data + 3, size - 3);
  try {
    auth::Verifier whole(fuzz_key(), options), pieces(fuzz_key(), options);
    begin(whole), begin(pieces);
    Record a, b;
    midhmi::fuzz::feed_whole_and_in_pieces(stream, sizes, whole, a, pieces, b);
    FUZZ_CHECK(whole.counters() == pieces.counters());
    FUZZ_CHECK(a.payloads == b.payloads && a.counters == b.counters);
    const auth::VerifierCounters c = whole.counters();
    FUZZ_CHECK(c.accepted == a.payloads.size());
    FUZZ_CHECK(a.bytes + c.bytes_skipped == stream.size());
    FUZZ_CHECK(whole.buffered() == 0);
    if (challenged) FUZZ_CHECK(whole.session() == kFuzzSession);
    if (window == 1 && challenged)  // one session, a byte stream: counters only go up
      for (std::size_t i = 1; i < a.counters.size(); ++i) FUZZ_CHECK(a.counters[i] > a.counters[i - 1]);

    auth::Verifier datagrams(fuzz_key(), options);
    begin(datagrams);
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
