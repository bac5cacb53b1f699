#pragma once
// One live device stream: a thread that reads the byte source (transport),
// parses it with the device's driver (the armband stream for the sEMG,
// LP-BUS for the IMUs), puts each sample on the session clock (the host's,
// through a ClockMap, or the device's own) and hands the samples to the
// session's thread through one lock-free ring of typed samples (EmgSample
// or ImuReading, in the types the Decoder's pushes take); the Inbox carries
// the rest: news, state, messages.
//
// Memory is bounded: the samples wait in the stream's one fixed ring. When
// the session falls behind, a reader of a byte stream (TCP, serial, file)
// stops reading until there is room, so the sender is slowed down by the
// link's own flow control and nothing is lost; a UDP reader, whose sender
// cannot be slowed, drops the samples and counts them
// (ReaderCounters::overflow).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "midhmi/core/link_key.hpp"
#include "midhmi/core/spsc_ring.hpp"
#include "midhmi/drivers/armband_stream.hpp"
#include "midhmi/drivers/auth_verifier.hpp"
#include "midhmi/drivers/lpbus_config.hpp"
#include "midhmi/online/input.hpp"
#include "midhmi/online/link_auth.hpp"
#include "midhmi/online/live_sample.hpp"
#include "midhmi/transport/byte_stream.hpp"
#include "midhmi/transport/endpoint.hpp"

namespace midhmi::online {

/// Host seconds, increasing: the clock the readers stamp arrivals with.
using HostClock = std::function<double()>;
/// The steady clock in seconds since this call.
HostClock steady_host_clock();

/// What the reader threads share with the session's thread. Everything in a
/// StreamReader marked "under the inbox lock" is guarded by `mutex`.
struct Inbox {
  /// Waits and timestamps with `c` (host seconds).
  explicit Inbox(HostClock c = steady_host_clock()) : clock(std::move(c)) {}
  /// Guards `changed`, `messages` and the readers' state (not their rings, which need no lock).
  std::mutex mutex;
  std::condition_variable news;   ///< the session waits on it for samples or a state change
  std::condition_variable room;   ///< readers of byte streams wait on it for room in a full ring
  bool changed = false;           ///< news since the session looked
  std::vector<std::string> messages;  ///< problems worth one line each
  /// Host seconds, for arrival times.
  HostClock clock;
  /// Host seconds now.
  double now() const { return clock(); }
};

/// What a StreamReader needs to parse its link: channel count, rates, limits, key.
struct ReaderConfig {
  /// sEMG channels of each armband frame.
  int emg_channels = 8;
  /// Hz, for concealing lost frames and spotting gaps.
  double emg_rate_hz = 2000;
  double max_gap_s = 0.05;     ///< lost sEMG up to this long is concealed; longer is a gap for the Decoder
  bool device_clock = false;   ///< true: the devices' own timestamps; false: mapped onto the host clock
  drivers::lpbus::Config lpbus_config;  ///< until the stream sends a GET_CONFIG reply
  std::size_t reorder_window = 0;       ///< armband frames held back to undo reordering (0: the link's, 8 over UDP, 1 otherwise)
  std::size_t queue_samples = 8192;     ///< samples the stream's ring holds
  std::optional<LinkKey> key;           ///< the link's key: then only frames that verify reach the parsers
  /// With a key, over UDP: seconds a frame's counter may lie from this
  /// host's clock (docs/protocols.md, "Sessions").
  double freshness_s = kDefaultFreshnessS;
};

/// What a stream reader saw on its link, since it started.
struct ReaderCounters {
  /// Bytes received, frames parsed and failed, bytes skipped while resynchronising.
  ///@{
  long bytes = 0, frames_ok = 0, frames_bad = 0, bytes_skipped = 0;
  ///@}
  /// Frames lost, duplicated, too late, or put back in order.
  ///@{
  long lost = 0, duplicates = 0, late = 0, reordered = 0;
  ///@}
  long unusable = 0;   ///< good frames that do not fit: wrong kind or channel count, fields missing, no layout
  /// Samples emitted, of them concealed, and reconnections of the link.
  ///@{
  long samples = 0, concealed = 0, reconnects = 0;
  ///@}
  long overflow = 0;   ///< samples dropped because the session fell behind (datagram links only)
  /// Jumps of the device's clock (forward or back) folded out of the timestamps (docs/protocols.md, "Device clocks").
  long clock_jumps = 0;
  drivers::auth::VerifierCounters auth;  ///< of the link's key (all zero without one)
  transport::LinkCounters link;          ///< what the endpoint refused or closed
};

/// A device clock that moves by more than this against what the stream's
/// samples say (the armband: its frames' sequence numbers; an IMU: the time
/// that passed on this host), forward or back, has jumped.
inline constexpr double kClockJumpS = 0.25;

/// The ring between a reader's thread (the producer) and the session's (the consumer).
///@{
using EmgRing = SpscRing<EmgSample>;
using ImuRing = SpscRing<ImuReading>;
///@}

/// Reads one link on its own thread and parses its bytes into timestamped samples.
class StreamReader {
 public:
  /// Opens the source (midhmi::Error naming the URL when it cannot be).
  StreamReader(StreamRole role, const std::string& url, const ReaderConfig& config, Inbox& inbox);
  ~StreamReader();
  StreamReader(const StreamReader&) = delete;
  StreamReader& operator=(const StreamReader&) = delete;

  /// Starts the thread (once).
  void start();
  /// Stops and joins the thread (what it published stays in its ring).
  void stop();

  /// As constructed.
  StreamRole role() const noexcept { return role_; }
  /// As constructed.
  const std::string& url() const noexcept { return url_; }
  /// The ring of an sEMG stream (nullptr for an IMU's), the session's
  /// thread its only consumer; no lock needed.
  EmgRing* emg_samples() noexcept { return emg_ring_.get(); }
  /// The ring of an IMU stream (nullptr for the sEMG's).
  ImuRing* imu_samples() noexcept { return imu_ring_.get(); }
  /// After popping from a full ring, the consumer calls this: a byte
  /// stream's reader may be waiting for the room (it takes the inbox lock
  /// only then).
  void popped() noexcept;
  // Under the inbox lock:
  bool ended() const noexcept { return ended_; }          ///< link closed (or file read) and not reopened
  bool has_data() const noexcept { return has_data_; }    ///< something arrived, ever
  /// Host seconds of the last bytes received, -1 before any.
  double last_bytes_at() const noexcept { return last_bytes_at_; }
  /// Counters as of the last hand-over.
  const ReaderCounters& counters() const noexcept { return counters_; }

 private:
  struct Parsers;
  void run();
  std::size_t parse(const std::uint8_t* data, std::size_t n, double arrival);  // the bytes that reached the parsers
  void parse_plain(const std::uint8_t* data, std::size_t n, double arrival);
  void finish_parsers(double arrival);
  void begin_session();
  void drop_if_nothing_verifies(std::size_t received, std::size_t used);
  void on_emg_frame(const drivers::armband::FrameView& v, double arrival);
  void emit_emg(std::uint64_t device_ns, const float* values, bool concealed, double arrival);
  template <class T>
  T* slot(SpscRing<T>& ring);  // the next slot to fill, nullptr when a datagram link drops the sample
  template <class T>
  void publish(SpscRing<T>& ring);
  double session_time(double device_s, double arrival, bool observe);
  void say(const std::string& message);   // a message to the session, as "<stream> (<url>): ..."
  void note(const std::string& message);  // the same, once per stream

  StreamRole role_;
  std::string url_;
  transport::Endpoint endpoint_;  // url_, parsed once
  ReaderConfig config_;
  Inbox& inbox_;
  std::unique_ptr<transport::ByteSource> source_;
  bool drop_when_full_;
  std::unique_ptr<drivers::auth::Verifier> verifier_;  // the link's, across its connections: none replays another
  std::unique_ptr<Parsers> parsers_;
  std::unique_ptr<EmgRing> emg_ring_;
  std::unique_ptr<ImuRing> imu_ring_;
  std::atomic<bool> wants_room_{false};  // the reader waits for room in its full ring
  bool published_ = false;               // reader thread: samples published since the last news
  std::thread thread_;
  std::atomic<bool> stop_{false};
  // Under the inbox lock:
  bool ended_ = false, has_data_ = false;
  double last_bytes_at_ = -1;
  ReaderCounters counters_;
  // Reader thread only:
  ReaderCounters retired_;  // of the parsers of earlier connections
  long samples_ = 0, concealed_ = 0, unusable_ = 0, bytes_ = 0, overflow_ = 0, clock_jumps_ = 0;
  void clock_jumped(double by_s);
  static constexpr std::size_t kVerified = std::size_t(-1);
  std::size_t unverified_ = 0;  // bytes of this connection before its first frame that verified; kVerified after it
  bool link_carried_ = false;   // this connection brought bytes that reached the parsers
  bool warned_ = false;
  bool said_without_sessions_ = false;  // the sender speaks envelopes without sessions: said once
  long connection_ = -1;  // the source's reconnects() when the present connection began
  ReaderCounters snapshot() const noexcept;
};

}  // namespace midhmi::online
