// The receiving side of the authenticated framing: stream resynchronisation
// (FrameSync), the checks of each frame, and the count of plain frames that
// arrive where only authenticated ones belong.
#include "midhmi/drivers/auth_verifier.hpp"

#include <algorithm>
#include <memory>
#include <string>

#include "midhmi/core/error.hpp"
#include "midhmi/drivers/anti_replay_window.hpp"
#include "midhmi/drivers/armband_parser.hpp"
#include "midhmi/drivers/frame_sync.hpp"
#include "midhmi/drivers/lpbus.hpp"
#include "midhmi/drivers/myo_bridge.hpp"

namespace midhmi::drivers::auth {
namespace {

// Counts the complete, valid plain frames of a link's protocol in the bytes
// outside envelopes: a sender without the key, or one stripping the
// envelope to downgrade the link. Counting only; nothing is decoded.
class PlainCounter {
 public:
  virtual ~PlainCounter() = default;
  virtual void feed(std::span<const std::uint8_t> bytes) = 0;
  virtual void finish() = 0;
  virtual std::uint64_t frames() const noexcept = 0;
};

template <class Framing>
class FramedPlainCounter final : public PlainCounter {
 public:
  explicit FramedPlainCounter(Framing f) : sync_(std::move(f)) {}
  void feed(std::span<const std::uint8_t> bytes) override {
    sync_.feed(bytes, [](std::span<const std::uint8_t>) {});
  }
  void finish() override {
    sync_.finish([](std::span<const std::uint8_t>) {});
  }
  std::uint64_t frames() const noexcept override { return sync_.counters().frames_ok; }

 private:
  FrameSync<Framing> sync_;
};

// JSON lines: a line that starts with '{' and ends with "}\n".
class JsonLineCounter final : public PlainCounter {
 public:
  void feed(std::span<const std::uint8_t> bytes) override {
    for (const std::uint8_t b : bytes) {
      if (b == '\n') {
        if (opens_ && last_ == '}') ++frames_;
        at_start_ = true;
        opens_ = false;
        last_ = 0;
        continue;
      }
      if (at_start_) opens_ = b == '{';
      at_start_ = false;
      last_ = b;
    }
  }
  void finish() override {
    at_start_ = true;
    opens_ = false;
    last_ = 0;
  }
  std::uint64_t frames() const noexcept override { return frames_; }

 private:
  bool at_start_ = true, opens_ = false;
  std::uint8_t last_ = 0;
  std::uint64_t frames_ = 0;
};

std::unique_ptr<PlainCounter> plain_counter(Content content) {
  switch (content) {
    case Content::armband:
      return std::make_unique<FramedPlainCounter<armband::Parser::Framing>>(armband::Parser::Framing{armband::ParserOptions{}.max_payload});
    case Content::myo_bridge: return std::make_unique<FramedPlainCounter<myo::BridgeParser::Framing>>(myo::BridgeParser::Framing{});
    case Content::lpbus: return std::make_unique<FramedPlainCounter<lpbus::Parser::Framing>>(lpbus::Parser::Framing{lpbus::kDefaultMaxPayload});
    case Content::json_lines: return std::make_unique<JsonLineCounter>();
  }
  throw ConfigError("authenticated framing: unknown content " + std::to_string(int(content)));
}

}  // namespace

struct Verifier::Impl {
  // The envelope as FrameSync sees it. frame_size and frame_valid also
  // count why a candidate failed: FrameSync calls frame_size once for a
  // header it rejects and frame_valid once per complete candidate, so each
  // rejection is counted exactly once.
  struct Framing {
    Impl* impl;
    std::span<const std::uint8_t> magic() const noexcept { return kMagic; }
    std::size_t header_size() const noexcept { return kHeaderSize; }
    std::size_t max_frame_size() const noexcept { return kOverhead + impl->options.max_payload; }
    std::size_t frame_size(std::span<const std::uint8_t> header) const noexcept {
      return impl->frame_size(header.first<kHeaderSize>());
    }
    // Only a frame that passes every check is a frame for FrameSync; any
    // other candidate costs it one byte, as in every framing of midhmi.
    bool frame_valid(std::span<const std::uint8_t> frame) const noexcept {
      const bool ok = impl->judge(frame);
      if (!ok) ++impl->stream_judged_rejected;
      return ok;
    }
  };

  // The HMACs start under the pre-shared key itself, which no session uses:
  // until a session is set, nothing verifies.
  Impl(const LinkKey& key, const VerifierOptions& o)
      : options(o),
        psk(key),
        hmac(key.bytes()),
        candidate(key.bytes()),
        window(o.replay_window),
        plain(plain_counter(o.content)),
        sync(Framing{this}) {}

  // 0 for a header that cannot start a frame of this link's size limits.
  std::size_t frame_size(std::span<const std::uint8_t, kHeaderSize> header) noexcept {
    const Header h = read_header(header);
    if (h.version != kVersion) {
      ++stream_wrong_version;
      if (h.version == kVersionWithoutSessions) {
        // An older sender's frame: its payload is its own rejection, not plain frames.
        ++without_sessions;
        plain_quiet_until = std::max(plain_quiet_until, resolved + kHeaderSizeWithoutSessions + kTagSize + h.payload_size);
      }
      return 0;
    }
    if (to_string(Content(h.content)).empty() || h.payload_size == 0 || h.payload_size > options.max_payload) {
      ++stream_malformed_header;
      return 0;
    }
    // Should this candidate be rejected (a bad tag, cut off), its bytes are
    // skipped one by one; the plain frames of its payload belong to that one
    // rejection and are not counted again.
    plain_quiet_until = std::max(plain_quiet_until, resolved + kOverhead + h.payload_size);
    return kOverhead + h.payload_size;
  }

  // The checks of a complete, well-formed frame, counting a failure: the
  // link and content, the counter, then the tag. The cheap checks come
  // first, so that frames replayed or moved from another link (a flood of
  // them included) cost no HMAC; neither changes any state, so a forgery
  // they reject is rejected anyway (counted by what it claims).
  bool judge(std::span<const std::uint8_t> frame) noexcept {
    const Header h = read_header(frame.first<kHeaderSize>());
    switch_session = false;
    if (h.link != options.link || h.content != static_cast<std::uint8_t>(options.content)) {
      ++wrong_link;
      return false;
    }
    const bool same = session != 0 && h.session == session;
    if (!same) {
      // Challenged: only the session sent to this connection. Announced: a
      // newer session, counting above everything the link accepted.
      if (options.sessions == VerifierOptions::Sessions::challenged || h.session == 0 || (any_accepted && h.counter <= highest_accepted)) {
        ++wrong_session;
        return false;
      }
    } else if (!window.fresh(h.counter)) {
      ++replayed;
      return false;
    }
    if (options.freshness_us > 0) {
      const std::uint64_t now = options.clock_us ? options.clock_us() : wall_clock_us();
      const std::uint64_t apart = h.counter > now ? h.counter - now : now - h.counter;
      if (apart > options.freshness_us) {
        ++stale;
        return false;
      }
    }
    const HmacSha256* mac = &hmac;
    if (!same) {
      // The candidate keeps its session's key: a flood in one forged session costs one derivation.
      if (candidate_session != h.session) {
        try {
          candidate.rekey(session_key(psk, h.session).bytes());
          candidate_session = h.session;
        } catch (...) {  // libsodium failed to start: nothing verifies
          ++bad_tag;
          return false;
        }
      }
      mac = &candidate;
    }
    if (!mac->verify(frame.first(frame.size() - kTagSize), frame.last(kTagSize))) {
      ++bad_tag;
      return false;
    }
    switch_session = !same;
    return true;
  }

  // A frame that passed judge(): a new announced session begins with it; its
  // counter is now seen; on to the sink.
  void accept(std::span<const std::uint8_t> frame, Sink& sink) {
    const Header h = read_header(frame.first<kHeaderSize>());
    if (switch_session) {
      std::swap(hmac, candidate);
      candidate_session = session;  // the candidate now holds the old session's key
      session = h.session;
      window = AntiReplayWindow(options.replay_window);
      switch_session = false;
    }
    window.accept(h.counter);
    highest_accepted = any_accepted ? std::max(highest_accepted, h.counter) : h.counter;
    any_accepted = true;
    ++accepted;
    sink.on_payload(VerifiedFrame{h.counter, frame.subspan(kHeaderSize, h.payload_size)});
  }

  std::array<std::uint8_t, Challenge::kSize> begin(std::uint64_t id) {
    if (options.sessions != VerifierOptions::Sessions::challenged)
      throw ConfigError("authenticated framing: link " + std::to_string(options.link) + " takes the sender's sessions; it sends no challenge");
    if (id == 0) throw ConfigError("authenticated framing: session id 0");
    hmac.rekey(session_key(psk, id).bytes());
    session = id;
    window = AntiReplayWindow(options.replay_window);
    any_accepted = false;
    return Challenge{options.link, options.content, id}.encode();
  }

  // Bytes FrameSync skipped: outside a frame with a bad tag they may hold plain frames.
  void skipped_bytes(std::span<const std::uint8_t> bytes) {
    const std::uint64_t start = resolved;
    resolved += bytes.size();
    if (resolved <= plain_quiet_until) return;
    if (start < plain_quiet_until) bytes = bytes.last(std::size_t(resolved - plain_quiet_until));
    plain->feed(bytes);
  }

  VerifierOptions options;
  LinkKey psk;                // the link's pre-shared key, from which each session's key is derived
  HmacSha256 hmac;            // under the present session's key
  HmacSha256 candidate;       // under the key of a session a frame announces, until it verifies
  std::uint64_t candidate_session = 0;  // whose key the candidate holds (0: the pre-shared key's)
  std::uint64_t session = 0;  // the present session (0: none yet)
  bool switch_session = false;  // the frame judge() passed begins a new announced session
  bool any_accepted = false;    // since the link (challenged: the session) began
  std::uint64_t highest_accepted = 0;
  AntiReplayWindow window;
  std::unique_ptr<PlainCounter> plain;
  FrameSync<Framing> sync;
  std::uint64_t resolved = 0;           // stream bytes resolved so far: good frames and skipped bytes
  std::uint64_t plain_quiet_until = 0;  // stream offset up to which skipped bytes lie inside a candidate envelope
  // Rejections of headers in a stream (FrameSync rejects the candidate) ...
  std::uint64_t stream_wrong_version = 0, stream_malformed_header = 0, stream_judged_rejected = 0;
  // ... of complete frames (stream and datagrams) ...
  std::uint64_t accepted = 0, wrong_link = 0, replayed = 0, bad_tag = 0, wrong_session = 0, stale = 0, without_sessions = 0;
  // ... and of datagrams; the bytes of rejected datagrams.
  std::uint64_t datagram_wrong_version = 0, datagram_malformed = 0, skipped = 0;
};

Verifier::Verifier(const LinkKey& key, VerifierOptions options) {
  if (to_string(options.content).empty())
    throw ConfigError("authenticated framing: unknown content " + std::to_string(int(options.content)));
  if (options.max_payload < 1 || options.max_payload > kMaxPayload)
    throw ConfigError("authenticated framing: a payload cap of " + std::to_string(options.max_payload) +
                      " bytes; it must be 1 .. 65535");
  impl_ = std::make_unique<Impl>(key, options);
}

Verifier::~Verifier() = default;
Verifier::Verifier(Verifier&&) noexcept = default;
Verifier& Verifier::operator=(Verifier&&) noexcept = default;

void Verifier::feed(std::span<const std::uint8_t> bytes, Sink& sink) {
  Impl& m = *impl_;
  m.sync.feed(
      bytes,
      [&](std::span<const std::uint8_t> frame) {
        m.resolved += frame.size();
        m.accept(frame, sink);
      },
      [&](std::span<const std::uint8_t> skipped) { m.skipped_bytes(skipped); });
}

void Verifier::finish(Sink& sink) {
  Impl& m = *impl_;
  m.sync.finish(
      [&](std::span<const std::uint8_t> frame) {
        m.resolved += frame.size();
        m.accept(frame, sink);
      },
      [&](std::span<const std::uint8_t> skipped) { m.skipped_bytes(skipped); });
  m.plain->finish();
}

void Verifier::feed_datagram(std::span<const std::uint8_t> d, Sink& sink) {
  Impl& m = *impl_;
  const bool magic = d.size() >= kMagic.size() && std::equal(kMagic.begin(), kMagic.end(), d.begin());
  if (!magic) {
    const std::uint64_t before = m.plain->frames();
    m.plain->feed(d);
    m.plain->finish();
    if (m.plain->frames() == before) ++m.datagram_malformed;  // not even a plain frame: noise
    m.skipped += d.size();
    return;
  }
  if (d.size() > 4 && d[4] != kVersion) {  // a version 1 datagram may be shorter than this version's header
    ++m.datagram_wrong_version;
    if (d[4] == kVersionWithoutSessions) ++m.without_sessions;
    m.skipped += d.size();
    return;
  }
  if (d.size() < kHeaderSize) {
    ++m.datagram_malformed;
    m.skipped += d.size();
    return;
  }
  const Header h = read_header(d.first<kHeaderSize>());
  if (to_string(Content(h.content)).empty() || h.payload_size == 0 || h.payload_size > m.options.max_payload ||
      d.size() != kOverhead + h.payload_size) {
    ++m.datagram_malformed;
    m.skipped += d.size();
    return;
  }
  if (!m.judge(d)) {
    m.skipped += d.size();
    return;
  }
  m.accept(d, sink);
}

VerifierCounters Verifier::counters() const noexcept {
  const Impl& m = *impl_;
  const FrameCounters& s = m.sync.counters();
  // FrameSync's rejections without a reason of their own: candidates cut off by the end of a stream.
  const std::uint64_t cut_off = s.frames_bad - m.stream_wrong_version - m.stream_malformed_header - m.stream_judged_rejected;
  VerifierCounters c;
  c.accepted = m.accepted;
  c.bad_tag = m.bad_tag;
  c.replayed = m.replayed;
  c.wrong_link = m.wrong_link;
  c.wrong_session = m.wrong_session;
  c.stale = m.stale;
  c.without_sessions = m.without_sessions;
  c.wrong_version = m.stream_wrong_version + m.datagram_wrong_version;
  c.malformed = m.stream_malformed_header + cut_off + m.datagram_malformed;
  c.unauthenticated = m.plain->frames();
  c.bytes_skipped = s.bytes_skipped + m.skipped;
  return c;
}

std::array<std::uint8_t, Challenge::kSize> Verifier::begin_session() { return impl_->begin(new_session_id()); }
std::array<std::uint8_t, Challenge::kSize> Verifier::begin_session(std::uint64_t session) { return impl_->begin(session); }
std::uint64_t Verifier::session() const noexcept { return impl_->session; }

std::size_t Verifier::buffered() const noexcept { return impl_->sync.buffered(); }
const VerifierOptions& Verifier::options() const noexcept { return impl_->options; }
bool Verifier::started() const noexcept { return impl_->window.started(); }
std::uint64_t Verifier::highest_counter() const noexcept { return impl_->window.highest(); }

}  // namespace midhmi::drivers::auth
