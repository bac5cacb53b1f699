#pragma once
// A decoding session: streams in, the Decoder in the middle, commands out
// (docs/decoder.md). What `midhmi serve` runs live, and what `midhmi
// decode` runs on a recording, so that both compute the same thing:
//
//   online::Session s(decoder, {.merge_wait_s = 0.1});
//   s.add_stream(StreamRole::emg, "tcp-listen://127.0.0.1:7000", s.reader_config());
//   s.add_stream(StreamRole::hand_imu, "tcp-listen://127.0.0.1:7001", s.reader_config());
//   s.add_sink(my_robot_sink);
//   s.start();
//   s.run({.duration_s = 60});
//   s.finish();
//
// The merge pushes the queued samples of all streams into the Decoder in
// session-time order (on equal times in the order the streams were added).
// A stream with nothing queued may still deliver an older sample, so the
// merge waits for it, up to merge_wait_s of its silence; then the others go
// ahead (it is "given up" until it delivers again). A recording's streams
// never wait. When the sEMG stops, the session polls the Decoder with the
// session time so that it holds position and grip at the window rate.
//
// Everything runs on the caller's thread but the readers (one thread per
// live stream). Memory is fixed once the streams are added.
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "midhmi/core/ring_buffer.hpp"
#include "midhmi/io/recording.hpp"
#include "midhmi/online/command_sink.hpp"
#include "midhmi/online/input.hpp"
#include "midhmi/online/live_input.hpp"
#include "midhmi/online/stream_reader.hpp"

namespace midhmi::online {

/// How a Session merges streams, keeps time and sizes its latency figures.
struct SessionOptions {
  /// How long a sample may wait for a silent stream that could still send
  /// an older one (0: arrival order, the lowest latency, no longer
  /// identical to offline decoding).
  double merge_wait_s = 0.1;
  /// The streams' own timestamps are the session time (senders that share
  /// one clock); otherwise each stream is mapped onto the host clock.
  bool device_clock = false;
  HostClock clock = steady_host_clock();  ///< host seconds: arrivals, latencies, waits
  std::size_t latency_history = 1 << 16;  ///< windows whose latency the session figures cover
};

/// What stops run().
struct RunLimits {
  double duration_s = 0;      ///< host seconds since start() (0: no limit)
  long max_windows = 0;       ///< window outputs sent (0: no limit)
  double idle_exit_s = 0;     ///< every stream silent this long, after data (0: never)
  const std::atomic<bool>* stop = nullptr;  ///< set from elsewhere (a signal handler)
};

/// Why run() returned.
enum class RunEnd { streams_ended, duration, max_windows, idle, stopped };

/// One stream's figures.
struct StreamStatus {
  /// Which Decoder push its samples go to.
  StreamRole role = StreamRole::emg;
  /// URL or recording source.
  std::string name;
  /// A live link (not a recording).
  bool live = false;
  ReaderCounters counters;     ///< live streams only
  long samples_in_period = 0;  ///< samples that arrived since the previous status
};

/// The session's figures; "period" ones cover the time since the previous status().
struct SessionStatus {
  /// Host seconds now, and the length of the period this status covers.
  ///@{
  double now = 0, period_s = 0;
  ///@}
  /// One per input, in the order they were added.
  std::vector<StreamStatus> streams;
  /// Window outputs and commands sent since start, and windows in this period.
  ///@{
  long windows = 0, commands = 0, windows_in_period = 0;
  ///@}
  /// Windows not valid in this period.
  long invalid_windows_in_period = 0;
  /// The Decoder's counts.
  DecoderStats decoder;
  /// Latency quantiles (a window's last sample arriving to its command
  /// sent), s, over the last latency_history windows.
  ///@{
  double latency_p50_s = NAN, latency_p99_s = NAN;
  ///@}
  /// The same over this period.
  ///@{
  double period_latency_p50_s = NAN, period_latency_p99_s = NAN;
  ///@}
};

/// Runs a Decoder on live streams or recordings: one session-time merge, holds, sinks and status.
class Session {
 public:
  /// `decoder` must outlive the session.
  explicit Session(Decoder& decoder, SessionOptions options = {});
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// A reader configuration for this decoder (channels, rate, its gap
  /// limit, clock, queue sizes; the reorder window the link's), to adjust
  /// (LP-BUS layout, key) and give to add_stream().
  ReaderConfig reader_config() const;
  /// A live device stream, read by its own thread from `url` once start()
  /// is called. midhmi::Error naming the URL when it cannot be opened.
  LiveInput& add_stream(StreamRole role, const std::string& url, const ReaderConfig& config);
  /// The streams of a recording (it must outlive the session); see
  /// recorded_inputs() for the errors.
  void add_recording(const io::Recording& recording, const std::string& source);
  /// Any other input (a test's samples, another driver).
  void add_input(std::unique_ptr<Input> input);
  /// Where the outputs go; the sink must outlive the session.
  void add_sink(CommandSink& sink);
  /// Called on the session's thread before every merge (e.g. to give the
  /// Decoder the robot's measured pose from a subscriber).
  void add_step_hook(std::function<void(Decoder&)> hook);

  /// Starts the live streams' threads.
  void start();
  /// One round: waits up to `timeout` for news from the live streams, then
  /// merges what has come into the Decoder, sends its outputs, and holds if
  /// the sEMG has stopped.
  void step(std::chrono::milliseconds timeout = std::chrono::milliseconds(20));
  /// Steps until every stream has ended or a limit is reached; `each_step`
  /// after every step (status lines, messages).
  RunEnd run(const RunLimits& limits, const std::function<void(Session&)>& each_step = {});
  /// The end: stops the readers and, with `flush`, pushes what is left
  /// without waiting, flushes the Decoder and sends the last outputs.
  void finish(bool flush = true);
  /// A recording's session at once: every sample in time order, no waiting,
  /// then (with `flush`) the Decoder's flush(); returns the outputs sent.
  /// Without `flush`, the samples were one block of a longer session: the
  /// Decoder keeps waiting for the next block's.
  long play(bool flush = true);

  /// Every stream has ended and nothing is queued.
  bool ended() const noexcept;
  /// Host seconds, the session's clock.
  double now() const { return options_.clock(); }
  /// Window outputs sent.
  long windows() const noexcept { return windows_; }
  /// Commands sent (windows and holds).
  long commands() const noexcept { return commands_; }
  /// The Decoder it drives.
  Decoder& decoder() noexcept { return decoder_; }
  /// Problems the readers (and step hooks) reported since the last call, one line each.
  std::vector<std::string> take_messages();
  /// Adds a message to those (from a step hook, a sink).
  void report(std::string message);
  /// The figures now; starts a new period.
  SessionStatus status();

 private:
  struct Stream;
  void collect();
  void merge(double now, bool final);
  void push(Stream& s);
  void drain();
  void emit();
  void maybe_hold(double now);
  Stream* emg_stream() noexcept;

  Decoder& decoder_;
  SessionOptions options_;
  Inbox inbox_;
  std::vector<std::unique_ptr<Stream>> streams_;
  std::vector<CommandSink*> sinks_;
  std::vector<std::function<void(Decoder&)>> hooks_;
  RingBuffer<double> arrival_;      // host arrival time of each accepted sEMG sample, by its index
  RingBuffer<long> concealed_;      // indices of concealed sEMG samples not yet behind every window
  RingBuffer<double> latency_, period_latency_;
  std::vector<double> scratch_;     // for the percentiles
  long emg_index_ = 0, windows_ = 0, commands_ = 0;
  long windows_at_status_ = 0, invalid_at_status_ = 0;
  double last_emg_t_ = 0, last_status_ = 0, started_ = 0;
  bool started_streams_ = false, finished_ = false;
  DecoderOutput out_;
};

}  // namespace midhmi::online
