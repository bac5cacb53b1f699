#pragma once
// The receiving side of an authenticated link (auth_frame.hpp): takes a
// byte stream (TCP, a serial line, a file) or datagrams (UDP), and hands on
// the payload of every frame whose tag, link and counter verify: only
// those bytes may reach the link's parser (armband::Parser, lpbus::Parser,
// myo::BridgeParser, a JSON-lines reader). Nothing else ever gets through:
// a link with a key never falls back to plain frames.
//
// Byte streams resynchronise after garbage by the rules of every framing of
// midhmi (frame_sync.hpp, docs/protocols.md "Resynchronisation"): a
// candidate is judged once complete, and the search resumes at the byte
// after a rejected start, so the result does not depend on the chunking.
// Datagrams carry exactly one frame each; counters may arrive out of order
// within the anti-replay window (anti_replay_window.hpp), as in DTLS.
//
// Sessions (docs/protocols.md, "Sessions"): a verifier of a TCP link is
// `challenged`: begin_session() draws a session id for each connection, whose
// challenge the receiver sends first, and only frames of that session verify.
// A verifier of a link whose sender cannot hear it (UDP, a file) takes the
// sender's `announced` session: a frame of a new session is taken when its
// tag verifies under that session's key and its counter lies above every
// counter accepted before (the senders count in wall-clock microseconds), and
// with a freshness bound, only a frame whose counter lies within that bound
// of the receiver's clock is taken at all.
//
// The checks, in order, and the counter each failure adds to:
//   no magic, but plain frames of the link's protocol      unauthenticated (per plain frame)
//   a version other than 2 (1: a sender without sessions)  wrong_version
//   an impossible header, a cut-off frame, a datagram that
//   is not exactly one frame, other bytes in a datagram     malformed
//   the link id or content of another link                  wrong_link
//   a session other than the challenged one, or an
//   announced one whose counter is not above the link's     wrong_session
//   a counter seen already or behind the window             replayed
//   a counter outside the freshness bound                   stale
//   the tag                                                 bad_tag
// The tag comes last: frames replayed, of other sessions or moved from
// another link, however many, cost no HMAC. Those two checks change nothing, and the window moves
// only for a frame whose tag verified, so a forgery cannot use them; a
// forgery that claims another link or an old counter is counted as what it
// claims. A rejected frame is one rejection, whatever its payload holds:
// the plain frames inside it are not counted again as unauthenticated.
//
// Accounting (byte streams): bytes fed = bytes of accepted frames +
// bytes_skipped + buffered(). Real time: every buffer is allocated at
// construction; feeding allocates nothing.
#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include "midhmi/core/link_key.hpp"
#include "midhmi/drivers/auth_frame.hpp"
#include "midhmi/drivers/callable_feeds.hpp"

namespace midhmi::drivers::auth {

/// Which link and protocol a verifier accepts, and its limits.
struct VerifierOptions {
  std::uint32_t link = 0;  ///< the link id frames must carry
  Content content = Content::armband;  ///< the payload protocol frames must carry
  /// Frames announcing a larger payload are rejected as malformed; also the
  /// size of the stream buffer. The default holds an armband frame at the
  /// armband parser's default cap (16 KiB of values + 40).
  std::size_t max_payload = 16384 + 64;
  /// Counters accepted out of order: 1 for byte streams (none), up to 64 for datagrams.
  std::size_t replay_window = 1;
  /// How the link's session is set: by the receiver's challenge, or announced by the sender.
  enum class Sessions : std::uint8_t {
    challenged,  ///< TCP: begin_session() for each connection; only that session verifies
    announced,   ///< UDP, files: the sender's session, a newer one taken when it verifies
  };
  Sessions sessions = Sessions::announced;  ///< how the link's session is set
  /// Announced sessions: a frame whose counter (the sender's wall clock in
  /// microseconds) lies further than this from the receiver's clock is stale.
  /// 0: no bound (a file, which is a recording).
  std::uint64_t freshness_us = 0;
  /// The receiver's clock for the freshness bound, in microseconds since
  /// 1970; nullptr: the system clock (wall_clock_us). Tests set their own.
  std::uint64_t (*clock_us)() = nullptr;
};

/// What a verifier did with the bytes it was given.
struct VerifierCounters {
  std::uint64_t accepted = 0;         ///< frames whose payload was handed on
  std::uint64_t bad_tag = 0;  ///< frames whose tag did not verify
  std::uint64_t replayed = 0;  ///< frames whose counter was seen already or fell behind the window
  std::uint64_t wrong_link = 0;  ///< frames of another link id or content
  std::uint64_t wrong_version = 0;  ///< frames of another format version
  /// Frames of version 1, from a sender without sessions (also in wrong_version).
  std::uint64_t without_sessions = 0;
  std::uint64_t wrong_session = 0;  ///< frames of a session other than the link's (an earlier one, a capture)
  std::uint64_t stale = 0;  ///< frames whose counter lies outside the freshness bound
  std::uint64_t malformed = 0;  ///< impossible headers, cut-off frames, datagrams not exactly one frame
  std::uint64_t unauthenticated = 0;  ///< plain frames of the link's protocol, outside any envelope
  std::uint64_t bytes_skipped = 0;    ///< bytes of rejected frames and of everything between frames
  /// Frames rejected, for every reason.
  std::uint64_t rejected() const noexcept {
    return bad_tag + replayed + wrong_link + wrong_version + malformed + unauthenticated + wrong_session + stale;
  }
  /// Field-wise equality (tests compare whole counter sets).
  friend bool operator==(const VerifierCounters&, const VerifierCounters&) = default;
};

/// Facts of an accepted frame.
struct VerifiedFrame {
  std::uint64_t counter = 0;  ///< the frame's counter
  std::span<const std::uint8_t> payload;  ///< valid during the callback only
};

/// The receiving side of an authenticated link: hands on the payload of every frame that verifies.
class Verifier : public CallableFeeds<Verifier, VerifiedFrame> {
 public:
  /// Receives the payload of each verified frame.
  class Sink {
   public:
    virtual ~Sink() = default;
    /// The payload is valid during the call only.
    virtual void on_payload(const VerifiedFrame& frame) = 0;
  };

  /// ConfigError for a replay window outside 1..64, an unknown content or a
  /// payload cap outside 1..65535. `key` is the link's pre-shared key.
  Verifier(const LinkKey& key, VerifierOptions options);
  ~Verifier();
  /// Moves the key, buffers and window; the moved-from verifier may only be destroyed or assigned.
  Verifier(Verifier&&) noexcept;
  /// Moves the key, buffers and window; the moved-from verifier may only be destroyed or assigned.
  Verifier& operator=(Verifier&&) noexcept;

  /// A challenged link's new session (each new connection): a fresh random
  /// id; only its frames verify from now on, counting from the start. Returns
  /// the challenge to send to the sender before anything else. ConfigError
  /// for an announced link.
  std::array<std::uint8_t, Challenge::kSize> begin_session();
  /// As begin_session(), with the session id given (not 0): for tests.
  std::array<std::uint8_t, Challenge::kSize> begin_session(std::uint64_t session);
  /// The link's session now (0: none yet).
  std::uint64_t session() const noexcept;

  /// Bytes of a stream, in chunks of any size.
  void feed(std::span<const std::uint8_t> bytes, Sink& sink);
  /// The end of a stream (or of one connection of it): a frame cut off is
  /// malformed; nothing stays buffered. The counters and the anti-replay
  /// window stay: a new connection of the same link cannot replay the old one.
  void finish(Sink& sink);
  /// One datagram: one frame, no more, no less.
  void feed_datagram(std::span<const std::uint8_t> datagram, Sink& sink);
  // feed(bytes, f) and finish(f) with a callable f, from CallableFeeds.
  using CallableFeeds<Verifier, VerifiedFrame>::feed;
  using CallableFeeds<Verifier, VerifiedFrame>::finish;

  /// As feed_datagram(datagram, Sink&), with a callable.
  template <std::invocable<const VerifiedFrame&> OnPayload>
  void feed_datagram(std::span<const std::uint8_t> datagram, OnPayload&& on_payload) {
    Adapter<OnPayload> a{on_payload};
    feed_datagram(datagram, static_cast<Sink&>(a));
  }

  VerifierCounters counters() const noexcept;  ///< since construction, across connections
  /// Stream bytes received but not yet resolved (a partial frame).
  std::size_t buffered() const noexcept;
  const VerifierOptions& options() const noexcept;  ///< as constructed
  /// Sessions come from the receiver's challenges (begin_session() on each new connection).
  bool challenged() const noexcept { return options().sessions == VerifierOptions::Sessions::challenged; }
  /// The highest counter accepted, if any.
  bool started() const noexcept;
  std::uint64_t highest_counter() const noexcept;  ///< meaningful once started()

 private:
  friend CallableFeeds<Verifier, VerifiedFrame>;
  template <class F>
  struct Adapter : Sink {
    explicit Adapter(F& f) : f_(f) {}
    void on_payload(const VerifiedFrame& v) override { f_(v); }
    F& f_;
  };
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace midhmi::drivers::auth
