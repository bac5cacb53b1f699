// The authenticated framing: HMAC-SHA-256 against RFC 4231, the frame
// encoder against test vectors computed independently (Python's hmac),
// every rejection reason of the verifier, resynchronisation, datagrams
// and the anti-replay window.
#include <gtest/gtest.h>

#include <numeric>
#include <set>
#include <string>

#include "midhmi/core/error.hpp"
#include "midhmi/drivers/anti_replay_window.hpp"
#include "midhmi/drivers/armband_stream.hpp"
#include "midhmi/drivers/auth_verifier.hpp"
#include "midhmi/drivers/byte_order.hpp"
#include "midhmi/drivers/lpbus.hpp"
#include "midhmi/drivers/myo_bridge.hpp"
#include "stream_helpers.hpp"

namespace midhmi::drivers::auth {
namespace {

using test::append;
using test::Bytes;
using test::hex;
constexpr std::uint64_t kTestSession = 0x1122334455667788;  // one session for every frame a test signs

Bytes text(const std::string& s) { return Bytes(s.begin(), s.end()); }

LinkKey key_0_to_31() {
  Bytes k(32);
  std::iota(k.begin(), k.end(), std::uint8_t{0});
  return LinkKey(k);
}
LinkKey other_key() {
  Bytes k(32, 0x5A);
  return LinkKey(k);
}

// --------------------------------------------------------------- HMAC

TEST(HmacSha256, Rfc4231TestCases) {
  // RFC 4231 section 4.2 (20-byte key), 4.3 ("Jefe"), 4.7 (131-byte key, hashed first).
  EXPECT_EQ(HmacSha256(Bytes(20, 0x0b)).mac(text("Hi There")),
            std::to_array<std::uint8_t>({0xb0, 0x34, 0x4c, 0x61, 0xd8, 0xdb, 0x38, 0x53, 0x5c, 0xa8, 0xaf, 0xce, 0xaf, 0x0b, 0xf1, 0x2b,
                                         0x88, 0x1d, 0xc2, 0x00, 0xc9, 0x83, 0x3d, 0xa7, 0x26, 0xe9, 0x37, 0x6c, 0x2e, 0x32, 0xcf, 0xf7}));
  EXPECT_EQ(HmacSha256(text("Jefe")).mac(text("what do ya want for nothing?")),
            std::to_array<std::uint8_t>({0x5b, 0xdc, 0xc1, 0x46, 0xbf, 0x60, 0x75, 0x4e, 0x6a, 0x04, 0x24, 0x26, 0x08, 0x95, 0x75, 0xc7,
                                         0x5a, 0x00, 0x3f, 0x08, 0x9d, 0x27, 0x39, 0x83, 0x9d, 0xec, 0x58, 0xb9, 0x64, 0xec, 0x38, 0x43}));
  EXPECT_EQ(HmacSha256(Bytes(131, 0xaa)).mac(text("Test Using Larger Than Block-Size Key - Hash Key First")),
            std::to_array<std::uint8_t>({0x60, 0xe4, 0x31, 0x59, 0x1e, 0xe0, 0xb6, 0x7f, 0x0d, 0x8a, 0x26, 0xaa, 0xcb, 0xf5, 0xb7, 0x7f,
                                         0x8e, 0x0b, 0xc6, 0x21, 0x37, 0x28, 0xc5, 0x14, 0x05, 0x46, 0x04, 0x0f, 0x0e, 0xe3, 0x7f, 0x54}));
}

TEST(HmacSha256, VerifiesTruncatedTagsAndReusesItsKeyedState) {
  const HmacSha256 h(text("Jefe"));
  const Bytes m = text("what do ya want for nothing?");
  const auto tag = h.mac(m);
  EXPECT_EQ(h.mac(m), tag);  // the keyed state is reused, not consumed
  EXPECT_TRUE(h.verify(m, std::span(tag).first(16)));
  EXPECT_TRUE(h.verify(m, tag));
  auto flipped = tag;
  flipped[15] ^= 0x01;
  EXPECT_FALSE(h.verify(m, std::span(flipped).first(16)));
  EXPECT_FALSE(h.verify(m, {}));
  Bytes other = m;
  other[0] ^= 0x80;
  EXPECT_FALSE(h.verify(other, std::span(tag).first(16)));
}

// --------------------------------------------------------------- encoder

// Test vectors of docs/protocols.md ("Test vectors"), computed with
// Python's hashlib (BLAKE2b with salt and personalisation, as libsodium's
// crypto_kdf_derive_from_key) and hmac modules, not with this code.
TEST(AuthFrame, TestVectors) {
  const LinkKey session = session_key(key_0_to_31(), kTestSession);
  EXPECT_EQ(Bytes(session.bytes().begin(), session.bytes().end()),
            hex("64 2f 67 ea 7d cc e3 96 11 f7 b2 ed 4e 22 33 b4 68 c1 a6 40 ea dd ea b6 95 09 16 9e c9 57 2b 1b"));
  Signer commands(key_0_to_31(), links::commands, Content::json_lines, kTestSession, Counting::sequence, 1);
  EXPECT_EQ(commands.sign(text("{\"t\":0}\n")),
            hex("4D 48 41 55 02 04 08 00 10 00 00 00 88 77 66 55 44 33 22 11 01 00 00 00 00 00 00 00 7B 22 74 22 3A 30 7D 0A "
                "15 45 F3 70 35 AC EF CC D2 E8 9B 10 51 77 92 D7"));
  EXPECT_EQ(commands.next_counter(), 2u);
  Signer hand(key_0_to_31(), links::hand_imu, Content::lpbus, kTestSession, Counting::sequence, 0x0102030405060708);
  EXPECT_EQ(hand.sign(lpbus::goto_command_mode()),
            hex("4D 48 41 55 02 03 0B 00 02 00 00 00 88 77 66 55 44 33 22 11 08 07 06 05 04 03 02 01 3A 01 00 06 00 00 00 07 00 0D 0A "
                "24 15 8C 59 9B 07 A3 B5 3E 50 5A 29 AF 2D DA D4"));
  const auto challenge = Challenge{links::emg, Content::armband, kTestSession}.encode();
  EXPECT_EQ(Bytes(challenge.begin(), challenge.end()), hex("4D 48 53 43 02 01 00 00 01 00 00 00 88 77 66 55 44 33 22 11"));
}

TEST(AuthFrame, SessionKeysDifferPerSessionAndSessionIdsAreRandom) {
  const LinkKey a = session_key(key_0_to_31(), 1), b = session_key(key_0_to_31(), 2), c = session_key(other_key(), 1);
  EXPECT_NE(Bytes(a.bytes().begin(), a.bytes().end()), Bytes(b.bytes().begin(), b.bytes().end()));
  EXPECT_NE(Bytes(a.bytes().begin(), a.bytes().end()), Bytes(c.bytes().begin(), c.bytes().end()));
  std::set<std::uint64_t> ids;
  for (int k = 0; k < 1000; ++k) ids.insert(new_session_id());
  EXPECT_EQ(ids.size(), 1000u);
  EXPECT_EQ(ids.count(0), 0u);
}

TEST(AuthFrame, AChallengeDecodesOrNamesTheByteThatIsWrong) {
  const auto good = Challenge{links::hand_imu, Content::lpbus, 77}.encode();
  const Challenge c = Challenge::decode(good);
  EXPECT_EQ(c.link, links::hand_imu);
  EXPECT_EQ(c.content, Content::lpbus);
  EXPECT_EQ(c.session, 77u);
  const auto refused = [&](std::size_t at, std::uint8_t value, const std::string& says) {
    Bytes b(good.begin(), good.end());
    b[at] = value;
    try {
      Challenge::decode(b);
      ADD_FAILURE() << "byte " << at << " = " << int(value) << " was taken";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("byte " + std::to_string(at) + ": " + says), std::string::npos) << e.what();
    }
  };
  refused(0, 'X', "not the magic");
  refused(4, 1, "version 1");
  refused(5, 9, "unknown content 9");
  refused(7, 1, "a reserved byte");
  Bytes zero(good.begin(), good.end());
  std::fill(zero.begin() + 12, zero.end(), 0);
  EXPECT_THROW(Challenge::decode(zero), InputError);
  EXPECT_THROW(Challenge::decode(Bytes(good.begin(), good.end() - 1)), InputError);
}

TEST(AuthFrame, SignerRefusesWhatCannotBeFramed) {
  Signer s(key_0_to_31(), 1, Content::armband, kTestSession, Counting::sequence, 0);
  EXPECT_THROW(s.sign(Bytes{}), ConfigError);
  EXPECT_THROW(s.sign(Bytes(65536, 1)), ConfigError);
  EXPECT_EQ(s.sign(Bytes(65535, 1)).size(), 65535 + kOverhead);
  Signer last(key_0_to_31(), 1, Content::armband, kTestSession, Counting::sequence, ~std::uint64_t{0});
  EXPECT_THROW(last.sign(Bytes{1}), ConfigError);
  EXPECT_THROW(Signer(key_0_to_31(), 1, Content(9), kTestSession, Counting::sequence, 0), ConfigError);
}

// --------------------------------------------------------------- verifier

struct Received {
  std::vector<Bytes> payloads;
  std::vector<std::uint64_t> counters;
  std::size_t frame_bytes = 0;
  auto sink() {
    return [this](const VerifiedFrame& f) {
      payloads.emplace_back(f.payload.begin(), f.payload.end());
      counters.push_back(f.counter);
      frame_bytes += f.payload.size() + kOverhead;
    };
  }
};

Bytes armband_frame(std::uint32_t sequence) {
  armband::Header h;
  h.kind = armband::StreamKind::emg;
  h.sequence = sequence;
  h.samples = 2;
  h.channels = 3;
  h.format = armband::SampleFormat::int16;
  h.scale = 0.5f;
  const std::vector<double> v{1, 2, 3, -1, -2, -3};
  return armband::encode_frame(h, armband::pack_values(h.format, h.scale, v));
}

VerifierOptions emg_link(std::size_t window = 1) {
  return VerifierOptions{.link = links::emg, .content = Content::armband, .replay_window = window};
}

// Feeds a stream whole, then byte by byte into a second verifier: both must agree.
Received stream(const Bytes& s, Verifier& v, VerifierCounters* byte_by_byte = nullptr, const VerifierOptions& o = emg_link()) {
  Received r;
  v.feed(s, r.sink());
  v.finish(r.sink());
  if (byte_by_byte) {
    Verifier w(key_0_to_31(), o);
    Received q;
    for (std::uint8_t b : s) w.feed(std::span(&b, 1), q.sink());
    w.finish(q.sink());
    EXPECT_EQ(q.payloads, r.payloads);
    *byte_by_byte = w.counters();
  }
  const auto c = v.counters();
  EXPECT_EQ(r.frame_bytes + c.bytes_skipped, s.size()) << "every byte is accounted for";
  EXPECT_EQ(v.buffered(), 0u);
  return r;
}

TEST(AuthVerifier, AcceptsSignedFramesAndResynchronisesAfterGarbage) {
  Signer signer(key_0_to_31(), links::emg, Content::armband, kTestSession, Counting::sequence, 1000);
  std::mt19937 rng(4);
  Bytes s = test::junk(rng, 57);
  std::vector<Bytes> sent;
  for (std::uint32_t k = 0; k < 6; ++k) {
    sent.push_back(armband_frame(k));
    append(s, signer.sign(sent.back()));
    if (k == 1) append(s, text("MHA"));                       // a partial magic
    if (k == 2) append(s, hex("4D 48 41 55 02 01 FF 00 01 00 00 00 88 77 66 55 44 33 22 11 D0 07 00 00 00 00 00 00"));  // a false start announcing 255 bytes...
    if (k == 3) append(s, test::junk(rng, 300, {0x4D}));      // ...that garbage completes
    if (k == 4) s.push_back(0x4D);                            // a stray first magic byte
  }
  Verifier v(key_0_to_31(), emg_link());
  VerifierCounters bytewise;
  const Received r = stream(s, v, &bytewise);
  EXPECT_EQ(r.payloads, sent);
  EXPECT_EQ(r.counters, (std::vector<std::uint64_t>{1000, 1001, 1002, 1003, 1004, 1005}));
  const auto c = v.counters();
  EXPECT_EQ(c.accepted, 6u);
  EXPECT_EQ(c.bad_tag, 1u);  // the false start, once complete
  EXPECT_EQ(c.replayed + c.wrong_link + c.wrong_version + c.unauthenticated, 0u);
  EXPECT_EQ(c, bytewise);
  EXPECT_TRUE(v.started());
  EXPECT_EQ(v.highest_counter(), 1005u);
}

TEST(AuthVerifier, AFrameWithAnotherKeyOrAChangedByteIsABadTag) {
  Signer good(key_0_to_31(), links::emg, Content::armband, kTestSession, Counting::sequence, 0), forger(other_key(), links::emg, Content::armband, kTestSession, Counting::sequence, 0);
  Bytes s;
  append(s, forger.sign(armband_frame(0)));
  Bytes changed = good.sign(armband_frame(1));
  changed[kHeaderSize + 10] ^= 0x01;  // a sample value
  append(s, changed);
  Bytes counter_changed = good.sign(armband_frame(2));
  counter_changed[20] ^= 0x01;  // the counter is covered too
  append(s, counter_changed);
  Bytes tag_changed = good.sign(armband_frame(3));
  tag_changed.back() ^= 0x80;
  append(s, tag_changed);
  append(s, good.sign(armband_frame(4)));
  Verifier v(key_0_to_31(), emg_link());
  VerifierCounters bytewise;
  const Received r = stream(s, v, &bytewise);
  ASSERT_EQ(r.payloads.size(), 1u);
  EXPECT_EQ(r.payloads[0], armband_frame(4));
  const auto c = v.counters();
  EXPECT_EQ(c.bad_tag, 4u);
  // Each forged frame held a plain armband frame: that is not counted again.
  EXPECT_EQ(c.unauthenticated, 0u);
  EXPECT_EQ(c.rejected(), 4u);
  EXPECT_EQ(c, bytewise);
}

TEST(AuthVerifier, ReplayedFramesAreRejectedAlsoOnANewConnection) {
  Signer signer(key_0_to_31(), links::emg, Content::armband, kTestSession, Counting::sequence, 50);
  std::vector<Bytes> frames;
  for (std::uint32_t k = 0; k < 4; ++k) frames.push_back(signer.sign(armband_frame(k)));
  Bytes s;
  for (const auto& f : frames) append(s, f);
  append(s, frames[3]);  // the same frame again
  append(s, frames[1]);  // an older one
  Verifier v(key_0_to_31(), emg_link());
  Received r = stream(s, v);
  EXPECT_EQ(r.payloads.size(), 4u);
  EXPECT_EQ(v.counters().replayed, 2u);
  // A new connection of the link (after finish) replaying the whole capture: nothing gets through.
  Received again;
  for (const auto& f : frames) v.feed(f, again.sink());
  v.finish(again.sink());
  EXPECT_TRUE(again.payloads.empty());
  EXPECT_EQ(v.counters().replayed, 6u);
  // The sender goes on: accepted.
  v.feed(signer.sign(armband_frame(4)), again.sink());
  EXPECT_EQ(again.payloads.size(), 1u);
}

TEST(AuthVerifier, FramesOfAnotherLinkAreRejectedEvenWithTheSameKey) {
  Signer forearm(key_0_to_31(), links::forearm_imu, Content::lpbus, kTestSession, Counting::sequence, 0), hand(key_0_to_31(), links::hand_imu, Content::lpbus, kTestSession, Counting::sequence, 0);
  Signer hand_as_armband(key_0_to_31(), links::hand_imu, Content::armband, kTestSession, Counting::sequence, 0);
  Bytes s;
  append(s, hand.sign(lpbus::goto_stream_mode()));
  append(s, forearm.sign(lpbus::goto_stream_mode()));  // spliced in from the forearm link
  append(s, hand_as_armband.sign(armband_frame(0)));   // the right link id, another protocol
  append(s, hand.sign(lpbus::goto_command_mode()));
  const VerifierOptions o{.link = links::hand_imu, .content = Content::lpbus};
  Verifier v(key_0_to_31(), o);
  VerifierCounters bytewise;
  const Received r = stream(s, v, &bytewise, o);
  EXPECT_EQ(r.payloads, (std::vector<Bytes>{lpbus::goto_stream_mode(), lpbus::goto_command_mode()}));
  EXPECT_EQ(v.counters().wrong_link, 2u);
  EXPECT_EQ(v.counters().rejected(), 2u);
  EXPECT_EQ(v.counters(), bytewise);
}

TEST(AuthVerifier, WrongVersionsAndImpossibleHeadersAreCountedApart) {
  Signer signer(key_0_to_31(), links::emg, Content::armband, kTestSession, Counting::sequence, 0);
  Bytes s = hex("4D 48 41 55 03 01 04 00");  // version 3
  append(s, Bytes(20, 0));                  // the rest of a 28-byte header
  append(s, hex("4D 48 41 55 02 01 00 00"));  // no payload
  append(s, Bytes(20, 0));
  append(s, hex("4D 48 41 55 02 07 04 00"));  // content 7
  append(s, Bytes(20, 0));
  append(s, signer.sign(armband_frame(1)));
  const Bytes last = signer.sign(armband_frame(2));
  append(s, test::prefix(last, last.size() - 1));  // cut off by the end of the stream
  Verifier v(key_0_to_31(), emg_link());
  VerifierCounters bytewise;
  const Received r = stream(s, v, &bytewise);
  ASSERT_EQ(r.payloads.size(), 1u);
  const auto c = v.counters();
  EXPECT_EQ(c.wrong_version, 1u);
  EXPECT_EQ(c.malformed, 3u);  // zero length, unknown content, cut off
  EXPECT_EQ(c.bad_tag, 0u);
  EXPECT_EQ(c.unauthenticated, 0u);  // the armband frame inside the cut-off one is part of that rejection
  EXPECT_EQ(c, bytewise);
  // A payload over the cap is impossible for this link.
  Verifier small(key_0_to_31(), VerifierOptions{.link = links::emg, .content = Content::armband, .max_payload = 16});
  Received none;
  small.feed(signer.sign(armband_frame(3)), none.sink());
  small.finish(none.sink());
  EXPECT_TRUE(none.payloads.empty());
  EXPECT_EQ(small.counters().malformed, 1u);
}

TEST(AuthVerifier, PlainFramesNeverGetThroughAndAreCountedAsUnauthenticated) {
  // A sender without the key, or one that stripped the envelopes.
  Bytes s;
  for (std::uint32_t k = 0; k < 5; ++k) append(s, armband_frame(k));
  Verifier v(key_0_to_31(), emg_link());
  VerifierCounters bytewise;
  EXPECT_TRUE(stream(s, v, &bytewise).payloads.empty());
  EXPECT_EQ(v.counters().unauthenticated, 5u);
  EXPECT_EQ(v.counters().rejected(), 5u);
  EXPECT_EQ(v.counters(), bytewise);

  Bytes imu;
  append(imu, lpbus::goto_command_mode());
  append(imu, lpbus::goto_stream_mode());
  Verifier lp(key_0_to_31(), VerifierOptions{.link = links::hand_imu, .content = Content::lpbus});
  EXPECT_TRUE(stream(imu, lp).payloads.empty());
  EXPECT_EQ(lp.counters().unauthenticated, 2u);

  Bytes bridge = myo::encode_bridge_frame(myo::BridgeKind::emg, 0, 0, Bytes(16, 1));
  Verifier my(key_0_to_31(), VerifierOptions{.link = links::myo_bridge, .content = Content::myo_bridge});
  EXPECT_TRUE(stream(bridge, my).payloads.empty());
  EXPECT_EQ(my.counters().unauthenticated, 1u);

  Verifier json(key_0_to_31(), VerifierOptions{.link = links::commands, .content = Content::json_lines});
  EXPECT_TRUE(stream(text("{\"t\":1}\n{\"t\":2}\nnot json\n"), json).payloads.empty());
  EXPECT_EQ(json.counters().unauthenticated, 2u);
}

TEST(AuthVerifier, DatagramsCarryOneFrameAndMayArriveOutOfOrderWithinTheWindow) {
  Signer signer(key_0_to_31(), links::emg, Content::armband, kTestSession, Counting::sequence, 100);
  std::vector<Bytes> f;
  for (std::uint32_t k = 0; k < 80; ++k) f.push_back(signer.sign(armband_frame(k)));  // counters 100..179
  Verifier v(key_0_to_31(), emg_link(8));
  Received r;
  for (int k : {0, 2, 1, 3, 9, 5, 4, 9, 1}) v.feed_datagram(f[std::size_t(k)], r.sink());
  EXPECT_EQ(r.counters, (std::vector<std::uint64_t>{100, 102, 101, 103, 109, 105, 104}));
  EXPECT_EQ(v.counters().replayed, 2u);  // 9 and 1 again
  v.feed_datagram(f[1], r.sink());       // 8 behind the highest (109): outside a window of 8
  v.feed_datagram(f[2], r.sink());       // seen
  v.feed_datagram(f[6], r.sink());       // 3 behind, not seen: reordered, accepted
  EXPECT_EQ(r.counters.back(), 106u);
  EXPECT_EQ(v.counters().replayed, 4u);
  v.feed_datagram(f[79], r.sink());      // any jump forward
  v.feed_datagram(f[70], r.sink());      // 9 behind: too old
  EXPECT_EQ(r.counters.back(), 179u);
  EXPECT_EQ(v.counters().replayed, 5u);
  EXPECT_EQ(v.counters().accepted, r.payloads.size());

  // Not exactly one frame: malformed; a plain frame: unauthenticated; noise: malformed.
  Bytes two = f[10];
  append(two, f[11]);
  v.feed_datagram(two, r.sink());
  v.feed_datagram(test::prefix(f[12], 30), r.sink());
  v.feed_datagram(text("MH"), r.sink());
  v.feed_datagram(armband_frame(0), r.sink());
  v.feed_datagram(Bytes(100, 0), r.sink());
  Bytes v9 = f[13];
  v9[4] = 9;
  v.feed_datagram(v9, r.sink());
  Bytes bad = signer.sign(armband_frame(80));  // a fresh counter, so that the tag is checked
  bad[30] ^= 4;
  v.feed_datagram(bad, r.sink());
  const auto c = v.counters();
  EXPECT_EQ(c.malformed, 4u);
  EXPECT_EQ(c.unauthenticated, 1u);
  EXPECT_EQ(c.wrong_version, 1u);
  EXPECT_EQ(c.bad_tag, 1u);
  EXPECT_EQ(c.accepted, 9u);
}

TEST(AuthVerifier, RefusesImpossibleOptions) {
  EXPECT_THROW(Verifier(key_0_to_31(), emg_link(0)), ConfigError);
  EXPECT_THROW(Verifier(key_0_to_31(), emg_link(65)), ConfigError);
  EXPECT_THROW(Verifier(key_0_to_31(), VerifierOptions{.content = Content(0)}), ConfigError);
  EXPECT_THROW(Verifier(key_0_to_31(), VerifierOptions{.max_payload = 65536}), ConfigError);
}

// --------------------------------------------------------------- sessions

std::vector<Bytes> signed_frames(Signer& s, std::uint32_t first, std::uint32_t count) {
  std::vector<Bytes> out;
  for (std::uint32_t k = first; k < first + count; ++k) out.push_back(s.sign(armband_frame(k)));
  return out;
}

TEST(AuthSession, AChallengedLinkTakesOnlyTheSessionItSent) {
  const VerifierOptions o{.link = links::emg, .content = Content::armband, .sessions = VerifierOptions::Sessions::challenged};
  Verifier v(key_0_to_31(), o);
  Signer first(key_0_to_31(), links::emg, Content::armband, 1001, Counting::sequence);
  const std::vector<Bytes> capture = signed_frames(first, 0, 3);
  Received r;
  v.feed(capture[0], r.sink());  // before any challenge: no session
  EXPECT_EQ(v.counters().wrong_session, 1u);
  const auto challenge = v.begin_session(1001);
  EXPECT_EQ(Challenge::decode(challenge).session, 1001u);
  for (const Bytes& f : capture) v.feed(f, r.sink());
  v.finish(r.sink());
  EXPECT_EQ(r.payloads.size(), 3u);
  // The next connection has a session of its own: the first one's frames, replayed, give nothing.
  const std::uint64_t second = Challenge::decode(v.begin_session()).session;
  EXPECT_NE(second, 1001u);
  EXPECT_EQ(v.session(), second);
  Received replayed;
  for (const Bytes& f : capture) v.feed(f, replayed.sink());
  v.finish(replayed.sink());
  EXPECT_TRUE(replayed.payloads.empty());
  EXPECT_EQ(v.counters().wrong_session, 4u);
  EXPECT_EQ(v.counters().replayed, 0u);  // counted as what they are: another session's
  // The genuine sender of the new session counts from 0 again.
  Signer now(key_0_to_31(), links::emg, Content::armband, second, Counting::sequence);
  for (const Bytes& f : signed_frames(now, 0, 2)) v.feed(f, replayed.sink());
  EXPECT_EQ(replayed.counters, (std::vector<std::uint64_t>{0, 1}));
  // A forger who knows the session id but not the key: a bad tag.
  Signer forger(other_key(), links::emg, Content::armband, second, Counting::sequence, 5);
  v.feed(forger.sign(armband_frame(9)), replayed.sink());
  EXPECT_EQ(v.counters().bad_tag, 1u);
  EXPECT_THROW(Verifier(key_0_to_31(), emg_link()).begin_session(), ConfigError);  // announced links send no challenge
}

TEST(AuthSession, AnAnnouncedLinkTakesANewerSessionAndRefusesAnEarlierOnesFrames) {
  Verifier v(key_0_to_31(), emg_link());
  Signer a(key_0_to_31(), links::emg, Content::armband, 0xA, Counting::sequence, 100);
  Signer b(key_0_to_31(), links::emg, Content::armband, 0xB, Counting::sequence, 500);
  const std::vector<Bytes> fa = signed_frames(a, 0, 3), fb = signed_frames(b, 3, 3);
  Received r;
  for (const Bytes& f : fa) v.feed(f, r.sink());
  for (const Bytes& f : fb) v.feed(f, r.sink());  // a restarted sender: counting above session A
  EXPECT_EQ(r.counters, (std::vector<std::uint64_t>{100, 101, 102, 500, 501, 502}));
  EXPECT_EQ(v.session(), 0xBu);
  v.feed(fa[2], r.sink());  // a frame of session A in session B
  Signer a_later(key_0_to_31(), links::emg, Content::armband, 0xA, Counting::sequence, 400);
  v.feed(a_later.sign(armband_frame(9)), r.sink());  // A again, but below B's counters
  v.finish(r.sink());
  EXPECT_EQ(r.payloads.size(), 6u);
  EXPECT_EQ(v.counters().wrong_session, 2u);
  // A forged new session (counting above, without the key) does not take the link.
  Signer forger(other_key(), links::emg, Content::armband, 0xC, Counting::sequence, 10'000);
  v.feed(forger.sign(armband_frame(10)), r.sink());
  EXPECT_EQ(v.counters().bad_tag, 1u);
  EXPECT_EQ(v.session(), 0xBu);
  v.feed(b.sign(armband_frame(11)), r.sink());
  EXPECT_EQ(r.counters.back(), 503u);
}

std::uint64_t g_now_us = 0;
std::uint64_t test_clock() { return g_now_us; }

TEST(AuthSession, DatagramsOutsideTheFreshnessBoundAreStale) {
  g_now_us = wall_clock_us();
  const VerifierOptions o{.link = links::emg, .content = Content::armband, .replay_window = 64, .freshness_us = 2'000'000, .clock_us = test_clock};
  Verifier v(key_0_to_31(), o);
  Signer s(key_0_to_31(), links::emg, Content::armband, 7, Counting::sequence, g_now_us - 1'500'000);
  Received r;
  v.feed_datagram(s.sign(armband_frame(0)), r.sink());  // 1.5 s old: fresh
  g_now_us += 10'000'000;                               // serve's clock moves on 10 s: the sender's counters are old now
  v.feed_datagram(s.sign(armband_frame(1)), r.sink());
  Signer ahead(key_0_to_31(), links::emg, Content::armband, 8, Counting::sequence, g_now_us + 3'000'000);
  v.feed_datagram(ahead.sign(armband_frame(2)), r.sink());  // 3 s ahead
  Signer live(key_0_to_31(), links::emg, Content::armband, 9, Counting::wall_clock_us, g_now_us);
  v.feed_datagram(live.sign(armband_frame(3)), r.sink());
  EXPECT_EQ(r.payloads.size(), 2u);
  EXPECT_EQ(v.counters().stale, 2u);
  EXPECT_EQ(v.session(), 9u);
}

TEST(AuthSession, FramesOfVersion1AreCountedAsASenderWithoutSessions) {
  // A version 1 frame of the test vectors: a sender from before sessions.
  const Bytes v1 = hex("4D 48 41 55 01 04 08 00 10 00 00 00 01 00 00 00 00 00 00 00 7B 22 74 22 3A 30 7D 0A "
                       "40 5F AE 00 13 F0 3A 77 09 55 60 52 E7 EF 3A BA");
  const VerifierOptions o{.link = links::commands, .content = Content::json_lines};
  Verifier v(key_0_to_31(), o);
  Bytes s = v1;
  append(s, v1);
  VerifierCounters bytewise;
  EXPECT_TRUE(stream(s, v, &bytewise, o).payloads.empty());
  EXPECT_EQ(v.counters().wrong_version, 2u);
  EXPECT_EQ(v.counters().without_sessions, 2u);
  EXPECT_EQ(v.counters().unauthenticated, 0u);  // the JSON line inside is that frame's rejection
  EXPECT_EQ(v.counters(), bytewise);
  Verifier d(key_0_to_31(), VerifierOptions{.link = links::commands, .content = Content::json_lines, .replay_window = 64});
  Received r;
  d.feed_datagram(v1, r.sink());
  EXPECT_EQ(d.counters().without_sessions, 1u);
}

// --------------------------------------------------------------- window

TEST(AntiReplayWindow, AcceptsEachCounterOnceWithinTheWindow) {
  AntiReplayWindow w(4);
  EXPECT_TRUE(w.fresh(10));
  w.accept(10);
  EXPECT_FALSE(w.fresh(10));
  EXPECT_TRUE(w.fresh(9));
  EXPECT_TRUE(w.fresh(7));
  EXPECT_FALSE(w.fresh(6));  // 4 behind: outside
  w.accept(8);
  EXPECT_FALSE(w.fresh(8));
  w.accept(12);  // moves on by 2: 8 is now 4 behind
  EXPECT_FALSE(w.fresh(8));
  EXPECT_TRUE(w.fresh(9));
  EXPECT_FALSE(w.fresh(10));  // still remembered
  w.accept(1000);             // a jump beyond the bitmap
  EXPECT_FALSE(w.fresh(999 - 3));
  EXPECT_TRUE(w.fresh(997));
  EXPECT_FALSE(w.fresh(1000));
  EXPECT_EQ(w.highest(), 1000u);

  AntiReplayWindow strict(1);
  strict.accept(5);
  EXPECT_FALSE(strict.fresh(5));
  EXPECT_FALSE(strict.fresh(4));
  EXPECT_TRUE(strict.fresh(6));

  AntiReplayWindow full(64);
  full.accept(~std::uint64_t{0} - 1);
  EXPECT_TRUE(full.fresh(~std::uint64_t{0}));
  EXPECT_TRUE(full.fresh(~std::uint64_t{0} - 64));
  EXPECT_FALSE(full.fresh(~std::uint64_t{0} - 65));
  full.accept(~std::uint64_t{0} - 64);
  EXPECT_FALSE(full.fresh(~std::uint64_t{0} - 64));

  EXPECT_THROW(AntiReplayWindow(0), ConfigError);
  EXPECT_THROW(AntiReplayWindow(65), ConfigError);
}

}  // namespace
}  // namespace midhmi::drivers::auth
