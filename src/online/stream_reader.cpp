#include "midhmi/online/stream_reader.hpp"

#include <algorithm>
#include <cmath>

#include "midhmi/online/clock_map.hpp"
#include "midhmi/drivers/armband_parser.hpp"
#include "midhmi/drivers/lpbus.hpp"
#include "midhmi/core/number_format.hpp"
#include "midhmi/online/link_auth.hpp"

namespace midhmi::online {

namespace arm = drivers::armband;
namespace lp = drivers::lpbus;

HostClock steady_host_clock() {
  const auto origin = std::chrono::steady_clock::now();
  return [origin] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - origin).count(); };
}

// The parsers of one connection: a reconnected sender starts afresh (its
// sequence numbers and timestamps restart), so each link gets new ones.
struct StreamReader::Parsers {
  arm::Parser armband;
  lp::Parser lpbus;
  ClockMap clock;
  std::vector<float> emg;
  bool have_emg = false;
  std::uint64_t last_emg_ns = 0;
  std::uint32_t last_sequence = 0;  // of the last armband frame delivered
  std::uint64_t last_frame_samples = 0;
  std::int64_t emg_shift_ns = 0;  // folds the device clock's jumps out of the sEMG's times
  std::uint64_t tick_base = 0;  // LP-BUS ticks are 32 bits: unwrapped here
  std::uint32_t last_ticks = 0;
  bool have_ticks = false;
  std::int64_t tick_shift = 0;  // folds the IMU clock's jumps out of its ticks
  std::uint64_t last_total_ticks = 0;
  double last_imu_arrival = 0;
  double last_t = -INFINITY;

  Parsers(const ReaderConfig& c)
      : armband(arm::ParserOptions{.reorder_window = c.reorder_window}),
        lpbus(lp::ParserOptions{.config = c.lpbus_config}),
        emg(std::size_t(c.emg_channels)) {}
};

namespace {

// A reorder window of 0 is the link's own: frames over UDP may come out of
// order, over TCP (and serial, files) never, and holding them there would
// only add latency.
ReaderConfig for_link(ReaderConfig c, const transport::Endpoint& e) {
  if (c.reorder_window == 0) c.reorder_window = e.kind == transport::Endpoint::Kind::udp ? 8 : 1;
  return c;
}

}  // namespace

StreamReader::StreamReader(StreamRole role, const std::string& url, const ReaderConfig& config, Inbox& inbox)
    : role_(role),
      url_(url),
      endpoint_(transport::Endpoint::parse(url)),
      config_(for_link(config, endpoint_)),
      inbox_(inbox),
      source_(transport::open_source(endpoint_)),
      drop_when_full_(endpoint_.kind == transport::Endpoint::Kind::udp),
      parsers_(std::make_unique<Parsers>(config_)),
      emg_ring_(role == StreamRole::emg
                    ? std::make_unique<EmgRing>(config.queue_samples, EmgSample{.channels = Eigen::VectorXf::Zero(config.emg_channels)})
                    : nullptr),
      imu_ring_(role == StreamRole::emg ? nullptr : std::make_unique<ImuRing>(config.queue_samples)) {
  if (config.key)
    verifier_ = std::make_unique<drivers::auth::Verifier>(
        make_verifier(*config.key, role_name(role), carrier_of(endpoint_), config.freshness_s));
}

StreamReader::~StreamReader() { stop(); }

void StreamReader::start() { thread_ = std::thread([this] { run(); }); }

void StreamReader::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

ReaderCounters StreamReader::snapshot() const noexcept {
  ReaderCounters c = retired_;
  const auto add = [&c](const drivers::FrameCounters& f) {
    c.frames_ok += long(f.frames_ok);
    c.frames_bad += long(f.frames_bad);
    c.bytes_skipped += long(f.bytes_skipped);
  };
  if (role_ == StreamRole::emg) {
    const arm::ParserCounters a = parsers_->armband.counters();
    add(a);
    c.lost += long(a.lost);
    c.duplicates += long(a.duplicates);
    c.late += long(a.late);
    c.reordered += long(a.reordered);
  } else {
    const lp::ParserCounters l = parsers_->lpbus.counters();
    add(l);
    c.lost += long(l.frames_lost);
  }
  c.bytes = bytes_;
  c.samples = samples_;
  c.concealed = concealed_;
  c.unusable = unusable_;
  c.reconnects = source_->reconnects();
  c.overflow = overflow_;
  c.clock_jumps = clock_jumps_;
  c.auth = verifier_ ? verifier_->counters() : drivers::auth::VerifierCounters{};
  c.link = source_->link_counters();
  return c;
}

// The next slot of the ring. When it is full, a byte stream waits for room
// (its sender waits with it); a datagram link drops the sample and counts
// it, and so does a reader that is stopping.
template <class T>
T* StreamReader::slot(SpscRing<T>& ring) {
  for (;;) {
    if (T* s = ring.try_slot()) return s;
    if (drop_when_full_ || stop_) {
      ++overflow_;
      return nullptr;
    }
    std::unique_lock lock(inbox_.mutex);
    wants_room_ = true;
    std::atomic_thread_fence(std::memory_order_seq_cst);  // the consumer's popped() sees the flag, or this sees its pop
    inbox_.changed = true;
    inbox_.news.notify_one();
    inbox_.room.wait_for(lock, std::chrono::milliseconds(50), [&] { return stop_ || ring.try_slot() != nullptr; });
    wants_room_ = false;
  }
}

template <class T>
void StreamReader::publish(SpscRing<T>& ring) {
  ring.publish();
  published_ = true;
}

void StreamReader::popped() noexcept {
  std::atomic_thread_fence(std::memory_order_seq_cst);  // the pop before the flag: see slot()
  if (!wants_room_.load()) return;
  std::lock_guard lock(inbox_.mutex);
  inbox_.room.notify_all();
}

void StreamReader::say(const std::string& message) {
  std::lock_guard lock(inbox_.mutex);
  inbox_.messages.push_back(std::string(role_name(role_)) + " (" + url_ + "): " + message);
}

void StreamReader::note(const std::string& message) {
  if (warned_) return;  // once per stream: a stream of bad frames must not flood stderr
  warned_ = true;
  say(message);
}

void StreamReader::clock_jumped(double by_s) {
  ++clock_jumps_;
  if (clock_jumps_ <= 3)  // the first few, each once: a clock that keeps jumping must not flood stderr
    say("the device's clock jumped by " + format_number(by_s) + " s; its samples go on from where they were (" +
        std::to_string(clock_jumps_) + " so far)");
}

double StreamReader::session_time(double device_s, double arrival, bool observe) {
  Parsers& p = *parsers_;
  if (config_.device_clock) return device_s;
  if (observe) p.clock.observe(device_s, arrival);
  // The estimate moves as pairs come in; the Decoder needs each stream's times increasing.
  const double t = std::max(p.clock.to_session(device_s), std::nextafter(p.last_t, INFINITY));
  p.last_t = t;
  return t;
}

void StreamReader::emit_emg(std::uint64_t device_ns, const float* values, bool concealed, double arrival) {
  const double t = session_time(double(device_ns) / 1e9, arrival, false);  // the clock moves on even when the sample is dropped
  ++samples_;
  if (concealed) ++concealed_;
  EmgSample* s = slot(*emg_ring_);
  if (s == nullptr) return;
  s->t = t;
  s->arrival = arrival;
  s->concealed = concealed;
  std::copy_n(values, config_.emg_channels, s->channels.data());
  publish(*emg_ring_);
}

void StreamReader::on_emg_frame(const drivers::armband::FrameView& v, double arrival) {
  Parsers& p = *parsers_;
  const arm::Header& h = v.header;
  if (h.kind != arm::StreamKind::emg || h.channels != config_.emg_channels) {
    ++unusable_;
    note("armband frames of kind '" + std::string(arm::to_string(h.kind)) + "' with " + std::to_string(h.channels) +
         " channels, the model reads emg with " + std::to_string(config_.emg_channels) + "; they are dropped");
    return;
  }
  const auto period_ns = std::uint64_t(std::llround(1e9 / config_.emg_rate_hz));
  const std::uint64_t frame_period = h.samples > 1 ? h.sample_period_ns : period_ns;
  // A clock jump: the frame's time is off by more than kClockJumpS from what
  // its sequence number says (frames lost included). It is folded out, so
  // that the samples go on on one time line, as the armband took them.
  const std::int64_t shifted_ns = std::int64_t(h.device_time_ns) + p.emg_shift_ns;  // may lie before 0 until folded
  std::uint64_t first_ns = std::uint64_t(std::max<std::int64_t>(shifted_ns, 0));
  if (p.have_emg) {
    const std::uint32_t step = h.sequence - p.last_sequence;  // frames since the last one (wraps)
    const std::uint64_t expected = p.last_emg_ns + frame_period + std::uint64_t(step - 1u) * p.last_frame_samples * frame_period;
    const double off_s = double(shifted_ns - std::int64_t(expected)) / 1e9;
    if (step >= 1 && step < (1u << 20) && std::abs(off_s) > kClockJumpS) {
      p.emg_shift_ns += std::int64_t(expected) - shifted_ns;
      first_ns = expected;
      clock_jumped(off_s);
    }
  }
  p.last_sequence = h.sequence;
  p.last_frame_samples = h.samples;
  const std::uint64_t last_ns = first_ns + (h.samples - 1u) * frame_period;
  if (!config_.device_clock) p.clock.observe(double(last_ns) / 1e9, arrival);  // sent after its last sample
  // Lost frames: the samples they held are concealed (the last sample
  // repeated at their times), up to max_gap_s, so that the windows stay
  // on the armband's sample grid; longer gaps stay gaps for the Decoder.
  if (p.have_emg && first_ns > p.last_emg_ns + period_ns + period_ns / 2) {
    const std::uint64_t gap = first_ns - p.last_emg_ns;
    if (double(gap) <= config_.max_gap_s * 1e9) {
      const std::uint64_t missing = std::uint64_t(std::llround(double(gap) / double(period_ns))) - 1;
      for (std::uint64_t k = 1; k <= missing; ++k) emit_emg(p.last_emg_ns + k * period_ns, p.emg.data(), true, arrival);
    }
  }
  for (std::size_t k = 0; k < h.samples; ++k) {
    for (std::size_t c = 0; c < h.channels; ++c) p.emg[c] = float(v.value(k, c));
    const std::uint64_t ns = first_ns + k * frame_period;
    if (p.have_emg && ns <= p.last_emg_ns) continue;  // not after the last one: the Decoder would reject it anyway
    emit_emg(ns, p.emg.data(), false, arrival);
    p.last_emg_ns = ns;
    p.have_emg = true;
  }
}

std::size_t StreamReader::parse(const std::uint8_t* data, std::size_t n, double arrival) {
  if (!verifier_) {
    parse_plain(data, n, arrival);
    return n;
  }
  // A link with a key: only the payloads of frames that verify reach the device parsers.
  std::size_t used = 0;
  const auto verified = [&](const drivers::auth::VerifiedFrame& f) {
    used += f.payload.size();
    parse_plain(f.payload.data(), f.payload.size(), arrival);
  };
  if (source_->datagrams()) verifier_->feed_datagram(std::span(data, n), verified);
  else verifier_->feed(std::span(data, n), verified);
  return used;
}

void StreamReader::parse_plain(const std::uint8_t* data, std::size_t n, double arrival) {
  Parsers& p = *parsers_;
  const std::span<const std::uint8_t> bytes(data, n);
  if (role_ == StreamRole::emg) {
    p.armband.feed(bytes, [&](const arm::FrameView& v) { on_emg_frame(v, arrival); });
    return;
  }
  p.lpbus.feed(bytes, [&](const lp::Sample& s) {
    const bool motion = s.has(lp::Field::acc) && s.has(lp::Field::gyro), quat = s.has(lp::Field::quaternion);
    if (role_ == StreamRole::hand_imu ? !motion : !quat) {
      ++unusable_;
      note("LP-BUS data frames carry " + s.config.describe() + "; the " +
           (role_ == StreamRole::hand_imu ? std::string("hand pose needs the gyroscope and accelerometer")
                                      : std::string("wrist needs the quaternion")) + "; they are dropped");
      return;
    }
    if (p.have_ticks && s.timestamp_ticks < p.last_ticks && p.last_ticks - s.timestamp_ticks > (1u << 31))
      p.tick_base += std::uint64_t(1) << 32;  // the 32-bit counter wrapped
    p.last_ticks = s.timestamp_ticks;
    const std::int64_t shifted = std::int64_t(p.tick_base + s.timestamp_ticks) + p.tick_shift;  // may lie before 0 until folded
    std::uint64_t total = std::uint64_t(std::max<std::int64_t>(shifted, 0));
    // A clock jump: back by more than kClockJumpS, or forward by more than
    // that beyond the time that passed here. LP-BUS has no sequence number,
    // so a sender faster than real time that also lost that much of its
    // stream is taken for a jump too. Folded out one tick after the last.
    if (p.have_ticks) {
      const double ahead_s = double(shifted - std::int64_t(p.last_total_ticks + 1)) / lp::kTicksPerSecond;
      if (ahead_s < -kClockJumpS || ahead_s > kClockJumpS + (arrival - p.last_imu_arrival)) {
        p.tick_shift += std::int64_t(p.last_total_ticks + 1) - shifted;
        total = p.last_total_ticks + 1;
        clock_jumped(ahead_s);
      }
    }
    p.last_total_ticks = total;
    p.last_imu_arrival = arrival;
    p.have_ticks = true;
    // ticks / 400 (not ticks * 0.0025) gives the very doubles k / 400 of a recording on the tick grid.
    const double device_s = double(total) / lp::kTicksPerSecond;
    const double t = session_time(device_s, arrival, true);
    ++samples_;
    ImuReading* r = slot(*imu_ring_);
    if (r == nullptr) return;
    r->motion.t = t;
    r->arrival = arrival;
    r->has_quat = quat;
    for (int k = 0; k < 3; ++k) {
      r->motion.acc[k] = motion ? s.get(lp::Field::acc)[std::size_t(k)] : 0.0;
      r->motion.gyro[k] = motion ? s.get(lp::Field::gyro)[std::size_t(k)] : 0.0;
    }
    const auto q = [&](std::size_t k) { return s.get(lp::Field::quaternion)[k]; };
    // LP-BUS quaternions are unit to the float's precision; the Decoder
    // reads them as given (as the recordings' readers do).
    r->quat = quat ? Quatd::from_unit_wxyz(q(0), q(1), q(2), q(3)) : Quatd::identity();
    publish(*imu_ring_);
  });
  if (p.lpbus.counters().data_undecoded > 0 && !p.lpbus.config())
    note("LP-BUS data frames before any layout: give --lpbus-config or let the sensor send its GET_CONFIG reply");
}

void StreamReader::finish_parsers(double arrival) {
  if (verifier_ && !source_->datagrams())  // a frame cut off by the link's end is counted, and the next link starts clean
    verifier_->finish([&](const drivers::auth::VerifiedFrame& f) { parse_plain(f.payload.data(), f.payload.size(), arrival); });
  // Frames held back in the reorder window for a missing one are delivered now.
  if (role_ == StreamRole::emg)
    parsers_->armband.finish([&](const arm::FrameView& v) { on_emg_frame(v, arrival); });
  else
    parsers_->lpbus.finish([](const lp::Sample&) {});  // a frame cut off by the end is counted bad
}

// A connection to a link with a key that has sent more than two of the
// largest frames before one that verifies is not the device (whose first
// frame is whole and signed): it is closed, so that a tcp-listen port
// serves the next waiting client instead of an intruder holding it.
void StreamReader::drop_if_nothing_verifies(std::size_t received, std::size_t used) {
  if (!verifier_ || source_->datagrams() || unverified_ == kVerified) return;
  if (used > 0) {
    unverified_ = kVerified;
    return;
  }
  unverified_ += received;
  const std::size_t limit = 2 * (drivers::auth::kOverhead + verifier_->options().max_payload);
  if (unverified_ <= limit) return;
  const long closed = source_->link_counters().closed_by_request;
  source_->close_connection();  // TCP only; a file or serial line goes on, its frames rejected
  if (source_->link_counters().closed_by_request > closed)
    note("closed a connection that sent " + std::to_string(unverified_) + " bytes without a frame that verifies with the link's key");
  unverified_ = kVerified;  // judged: once per connection
}

// A new connection of a TCP link with a key: a new session, whose challenge
// goes to the sender first; nothing from an earlier session verifies in it.
void StreamReader::begin_session() {
  if (!verifier_ || !verifier_->challenged()) return;
  const auto challenge = verifier_->begin_session();
  if (!source_->reply(challenge)) note("could not send the session challenge to the new connection");
}

void StreamReader::run() {
  std::vector<std::uint8_t> buffer(1 << 16);
  bool was_connected = false;
  while (!stop_) {
    const std::size_t n = source_->read(buffer, std::chrono::milliseconds(50));
    const double arrival = inbox_.now();
    const bool connected = source_->connected(), finished = source_->finished();
    std::size_t used = 0;  // bytes that reached the parsers: on a link with a key, those that verified
    if (connected && (!was_connected || source_->reconnects() != connection_)) {
      unverified_ = 0, link_carried_ = false;
      connection_ = source_->reconnects();
      begin_session();
    }
    if (n > 0) {
      bytes_ += long(n);
      used = parse(buffer.data(), n, arrival);
    }
    link_carried_ = link_carried_ || used > 0;
    if (verifier_ && !said_without_sessions_ && verifier_->counters().without_sessions > 0) {
      said_without_sessions_ = true;
      say("the sender sends authenticated frames of version 1, without sessions: it must answer the receiver's "
          "challenge and sign in its session (version 2; docs/protocols.md, \"Sessions\"). Update the device's "
          "firmware or bridge, or the midhmi that sends; its frames are refused");
    }
    drop_if_nothing_verifies(n, used);
    const bool closed = (was_connected && !connected) || finished;
    // Only the end of a link that carried the device's data ends the stream:
    // a connection that brought nothing (a port scan, an intruder without
    // the key) does not make serve think the device is done.
    const bool stream_ended = finished || (closed && link_carried_);
    if (closed) {
      finish_parsers(arrival);
      const ReaderCounters c = snapshot();
      retired_ = c;
      retired_.bytes = retired_.samples = retired_.concealed = retired_.unusable = retired_.reconnects = retired_.overflow =
          retired_.clock_jumps = 0;
      parsers_ = std::make_unique<Parsers>(config_);
    }
    {
      std::lock_guard lock(inbox_.mutex);
      if (published_) has_data_ = true;
      const bool state_change = stream_ended || (connected && !was_connected && ended_);
      if (used > 0) last_bytes_at_ = arrival;  // forged bytes do not make a silent device look alive
      if (stream_ended) ended_ = true;
      if (connected && !was_connected) ended_ = false;  // a new link: the stream is back
      counters_ = snapshot();
      if (published_ || used > 0 || state_change) {  // a flood of forged frames does not wake the main thread
        inbox_.changed = true;
        inbox_.news.notify_one();
      }
      published_ = false;
    }
    was_connected = connected && !finished;
    if (finished) break;
  }
}

}  // namespace midhmi::online
