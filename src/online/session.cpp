#include "midhmi/online/session.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <tuple>

#include "midhmi/core/statistics.hpp"
#include "midhmi/online/recorded_input.hpp"

namespace midhmi::online {

struct Session::Stream {
  std::unique_ptr<Input> input;
  LiveInput* live = nullptr;            // the same object, when it is a live stream
  std::optional<double> waiting_since;  // the merge has been waiting for this stream since (host s)
  bool given_up = false;                // silent past the wait: samples of the others go ahead
  long period_samples = 0;              // arrived in the current status period
};

Session::Session(Decoder& decoder, SessionOptions options)
    : decoder_(decoder),
      options_(std::move(options)),
      inbox_(options_.clock),
      arrival_(1 << 16),
      concealed_(1 << 16),
      latency_(options_.latency_history),
      period_latency_(options_.latency_history),
      scratch_(options_.latency_history) {
  out_.probabilities = Eigen::VectorXf::Zero(Eigen::Index(decoder.class_names().size()));
  started_ = last_status_ = now();
}

Session::~Session() {
  for (auto& s : streams_)
    if (s->live) s->live->stop();
}

ReaderConfig Session::reader_config() const {
  ReaderConfig c;
  c.emg_channels = decoder_.emg_channels();
  c.emg_rate_hz = decoder_.emg_rate_hz();
  c.max_gap_s = decoder_.options().max_gap_s;  // the reader conceals what the Decoder would not call a gap
  c.device_clock = options_.device_clock;
  // Room for the samples of twice the merge's wait at the sEMG rate, and
  // never less than two seconds of it.
  c.queue_samples = std::size_t(std::ceil(std::max(2.0, 2 * options_.merge_wait_s) * c.emg_rate_hz)) + 1024;
  return c;
}

LiveInput& Session::add_stream(StreamRole role, const std::string& url, const ReaderConfig& config) {
  auto live = std::make_unique<LiveInput>(role, url, config, inbox_);
  LiveInput& ref = *live;
  add_input(std::move(live));
  streams_.back()->live = &ref;
  if (started_streams_) ref.start();
  return ref;
}

void Session::add_recording(const io::Recording& recording, const std::string& source) {
  for (auto& in : recorded_inputs(recording, decoder_, source)) add_input(std::move(in));
}

void Session::add_input(std::unique_ptr<Input> input) {
  auto s = std::make_unique<Stream>();
  s->input = std::move(input);
  streams_.push_back(std::move(s));
}

void Session::add_sink(CommandSink& sink) { sinks_.push_back(&sink); }
void Session::add_step_hook(std::function<void(Decoder&)> hook) { hooks_.push_back(std::move(hook)); }

void Session::start() {
  started_ = last_status_ = now();
  started_streams_ = true;
  for (auto& s : streams_)
    if (s->live) s->live->start();
}

Session::Stream* Session::emg_stream() noexcept {
  for (auto& s : streams_)
    if (s->input->role() == StreamRole::emg) return s.get();
  return nullptr;
}

bool Session::ended() const noexcept {
  for (const auto& s : streams_)
    if (!s->input->ended() || !s->input->empty()) return false;
  return true;
}

std::vector<std::string> Session::take_messages() {
  std::vector<std::string> m;
  std::lock_guard lock(inbox_.mutex);
  m.swap(inbox_.messages);
  return m;
}

void Session::report(std::string message) {
  std::lock_guard lock(inbox_.mutex);
  inbox_.messages.push_back(std::move(message));
}

// Takes what the readers have delivered (under the inbox lock).
void Session::collect() {
  for (auto& s : streams_) {
    const long n = s->input->collect();
    if (n > 0) {
      s->period_samples += n;
      s->waiting_since.reset();
      s->given_up = false;
    }
  }
}

void Session::step(std::chrono::milliseconds timeout) {
  {
    std::unique_lock lock(inbox_.mutex);
    inbox_.news.wait_for(lock, timeout, [&] { return inbox_.changed; });
    inbox_.changed = false;
    collect();
  }
  for (auto& hook : hooks_) hook(decoder_);
  const double t = now();
  merge(t, false);
  maybe_hold(t);
}

RunEnd Session::run(const RunLimits& limits, const std::function<void(Session&)>& each_step) {
  for (;;) {
    step();
    if (each_step) each_step(*this);
    const double t = now();
    bool all_idle = true;
    for (const auto& s : streams_) all_idle = all_idle && s->input->has_data() && t - s->input->last_activity() > limits.idle_exit_s;
    if (limits.stop && limits.stop->load()) return RunEnd::stopped;
    if (ended()) return RunEnd::streams_ended;
    if (limits.duration_s > 0 && t - started_ >= limits.duration_s) return RunEnd::duration;
    if (limits.max_windows > 0 && windows_ >= limits.max_windows) return RunEnd::max_windows;
    if (limits.idle_exit_s > 0 && all_idle) return RunEnd::idle;
  }
}

void Session::finish(bool flush) {
  if (finished_) return;
  finished_ = true;
  for (auto& s : streams_)
    if (s->live) s->live->stop();
  // What the readers had left, with the frames their reorder windows still held.
  for (;;) {
    {
      std::lock_guard lock(inbox_.mutex);
      collect();
    }
    bool queued = false;
    for (const auto& s : streams_) queued = queued || !s->input->empty();
    if (!queued || !flush) break;
    merge(now(), true);
  }
  if (!flush) return;
  decoder_.flush();
  drain();
}

long Session::play(bool flush) {
  const long before = commands_;
  merge(now(), true);
  if (flush) {
    decoder_.flush();
    drain();
  }
  finished_ = true;
  return commands_ - before;
}

void Session::merge(double t, bool final) {
  for (;;) {
    Stream* best = nullptr;
    for (auto& s : streams_)
      if (!s->input->empty() && (!best || s->input->front_t() < best->input->front_t())) best = s.get();
    if (!best) return;
    if (!final)
      for (auto& s : streams_) {
        if (s.get() == best || !s->input->empty() || s->input->ended() || s->given_up) continue;
        if (!s->waiting_since) s->waiting_since = t;
        if (t - *s->waiting_since < options_.merge_wait_s) return;
        s->given_up = true;
      }
    push(*best);
  }
}

void Session::push(Stream& s) {
  const StreamRole role = s.input->role();
  const double t = s.input->front_t();
  const Pushed p = s.input->push_front(decoder_);
  if (role == StreamRole::emg && p.admission == Admission::accepted) {  // it is sample `emg_index_` of the windows
    arrival_.push_back(p.arrival);
    if (p.concealed) concealed_.push_back(emg_index_);
    ++emg_index_;
    last_emg_t_ = t;
  }
  drain();
}

void Session::drain() {
  while (decoder_.poll(out_)) emit();
}

void Session::emit() {
  CommandContext x;
  if (out_.window >= 0) {
    const long first = out_.window * decoder_.window_step(), last = first + decoder_.window_length() - 1;
    while (!concealed_.empty() && concealed_.front() < first) concealed_.pop_front();
    for (std::size_t k = 0; k < concealed_.size() && concealed_[k] <= last; ++k) ++x.concealed;
    if (arrival_.holds(last) && std::isfinite(arrival_.at_index(last))) x.latency_s = now() - arrival_.at_index(last);
    ++windows_;
  }
  for (CommandSink* sink : sinks_) sink->send(out_, decoder_.class_names(), x);
  ++commands_;
  if (x.latency_s) {
    latency_.push_back(*x.latency_s);
    period_latency_.push_back(*x.latency_s);
  }
}

// The sEMG has stopped: holds at the window-step rate (docs/decoder.md).
void Session::maybe_hold(double t) {
  const Stream* e = emg_stream();
  if (!e || emg_index_ == 0 || !e->input->empty() || t - e->input->last_activity() <= decoder_.window_step_s()) return;
  for (const auto& s : streams_)
    if (!s->input->empty()) return;
  // On the devices' clock a pause of the sender is no silence of the
  // device until it outlasts the merge's patience too.
  if (options_.device_clock && t - e->input->last_activity() <= options_.merge_wait_s) return;
  // The session time now: on the host clock it is the host's; on the
  // devices' clock, the last sEMG time plus the silence since.
  const double session_now = options_.device_clock ? last_emg_t_ + (t - e->input->last_activity()) : t;
  while (decoder_.poll(out_, session_now)) emit();
}

namespace {

// p50 and p99 of a ring's values, through a scratch vector of its capacity.
std::pair<double, double> p50_p99(const RingBuffer<double>& r, std::vector<double>& scratch) {
  for (std::size_t i = 0; i < r.size(); ++i) scratch[i] = r[i];
  const std::span<double> v(scratch.data(), r.size());
  const double p50 = percentile_in_place(v, 0.5);
  return {p50, percentile_in_place(v, 0.99)};
}

}  // namespace

SessionStatus Session::status() {
  SessionStatus st;
  st.now = now();
  st.period_s = std::max(1e-3, st.now - last_status_);
  for (auto& s : streams_) {
    StreamStatus ss;
    ss.role = s->input->role();
    ss.name = s->input->name();
    ss.live = s->live != nullptr;
    if (s->live) ss.counters = s->live->counters();
    ss.samples_in_period = s->period_samples;
    s->period_samples = 0;
    st.streams.push_back(std::move(ss));
  }
  st.windows = windows_;
  st.commands = commands_;
  st.windows_in_period = windows_ - windows_at_status_;
  st.decoder = decoder_.stats();
  st.invalid_windows_in_period = st.decoder.invalid_windows - invalid_at_status_;
  std::tie(st.latency_p50_s, st.latency_p99_s) = p50_p99(latency_, scratch_);
  std::tie(st.period_latency_p50_s, st.period_latency_p99_s) = p50_p99(period_latency_, scratch_);
  period_latency_.clear();
  windows_at_status_ = windows_;
  invalid_at_status_ = st.decoder.invalid_windows;
  last_status_ = st.now;
  return st;
}

}  // namespace midhmi::online
