#include "midhmi/online/guided_recorder.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <nlohmann/json.hpp>

#include "midhmi/core/error.hpp"
#include "midhmi/online/live_input.hpp"
#include "midhmi/online/session.hpp"

namespace midhmi::online {

namespace {

// One stream's rows since the last write, in the writer's shapes.
struct Block {
  std::vector<double> t;
  std::vector<float> emg;  // row-major, channels per sample
  std::vector<double> acc, gyro, quat;
  void clear() {
    t.clear();
    emg.clear();
    acc.clear();
    gyro.clear();
    quat.clear();
  }
};

}  // namespace

struct GuidedRecorder::Impl {
  GuidedRecorderOptions o;
  CueSchedule schedule;
  GuidedStreams urls;
  Inbox inbox;
  std::vector<std::unique_ptr<LiveInput>> inputs;
  std::vector<Block> blocks;
  std::vector<double> last_t;      // per input: the newest session time written
  std::vector<double> last_seen;   // per input: host time a sample last arrived (-1: never)
  std::vector<long> written, in_period;
  std::vector<int> label_index;    // protocol class -> index into the file's label names
  std::filesystem::path out_path;
  std::string notes_text;
  std::optional<io::RecordingWriter> writer;  // created once the streams are open: a bad URL leaves no file
  long dropped = 0;
  // The energy map: a ring of the newest sEMG samples.
  std::vector<float> energy_ring, rms;
  std::size_t energy_at = 0, energy_filled = 0;

  Impl(GuidedProtocol p, const GuidedStreams& s, const std::filesystem::path& out, GuidedRecorderOptions opt)
      : o(std::move(opt)), schedule(std::move(p), o.pause_after_s), urls(s), out_path(out), notes_text(info_for(o, schedule.protocol(), s).notes) {
    const std::vector<std::string> classes = schedule.protocol().classes();
    if (o.label_names.empty()) o.label_names = classes;
    for (const auto& c : classes) {
      const auto it = std::find(o.label_names.begin(), o.label_names.end(), c);
      if (it == o.label_names.end())
        throw ConfigError("protocol '" + schedule.protocol().name + "': its class '" + c + "' is not among the label names");
      label_index.push_back(int(it - o.label_names.begin()));
    }
    o.reader.emg_channels = o.emg_channels;
    o.reader.emg_rate_hz = o.emg_rate_hz;
    o.reader.device_clock = false;  // the cues are on this machine's clock: so are the samples
    const auto add = [&](StreamRole role, const std::string& url, const std::optional<LinkKey>& key) {
      if (url.empty()) return;
      ReaderConfig c = o.reader;
      c.key = key;
      inputs.push_back(std::make_unique<LiveInput>(role, url, c, inbox));
    };
    add(StreamRole::emg, s.emg, s.emg_key);
    add(StreamRole::hand_imu, s.hand, s.hand_key);
    add(StreamRole::forearm_imu, s.forearm, s.forearm_key);
    blocks.resize(inputs.size());
    last_t.assign(inputs.size(), -1e300);
    last_seen.assign(inputs.size(), -1);
    written.assign(inputs.size(), 0);
    in_period.assign(inputs.size(), 0);
    writer.emplace(out, info_for(o, schedule.protocol(), s));
    writer->declare_emg(o.emg_channels, o.emg_rate_hz, o.emg_layout);
    if (!s.hand.empty()) writer->declare_imu("hand_imu", o.imu_rate_hz, GravityMode::included, true, true, true);
    if (!s.forearm.empty()) writer->declare_imu("forearm_imu", o.imu_rate_hz, GravityMode::included, true, true, true);
    writer->declare_labels(o.label_names);
    const std::size_t window = std::size_t(std::max(1.0, std::round(0.1 * o.emg_rate_hz)));  // 100 ms
    energy_ring.assign(window * std::size_t(o.emg_channels), 0.0f);
    rms.assign(std::size_t(o.emg_channels), 0.0f);
  }

  static io::RecordingInfo info_for(const GuidedRecorderOptions& o, const GuidedProtocol& p, const GuidedStreams& s) {
    io::RecordingInfo i = o.info;
    i.device = "emg " + s.emg + (s.hand.empty() ? "" : "; hand IMU " + s.hand) + (s.forearm.empty() ? "" : "; forearm IMU " + s.forearm);
    nlohmann::ordered_json notes = {{"guided_recording", {{"protocol", nlohmann::json::parse(p.to_json())},
                                                          {"devices", {{"emg", s.emg}, {"hand_imu", s.hand}, {"forearm_imu", s.forearm}}},
                                                          {"labels", "cues"}}}};
    if (!o.info.notes.empty()) notes["notes"] = o.info.notes;
    i.notes = notes.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);  // a URL need not be UTF-8
    return i;
  }

  // The pauses, known only now, beside the protocol in the notes.
  void rewrite_notes() {
    nlohmann::ordered_json notes = nlohmann::ordered_json::parse(notes_text);
    nlohmann::ordered_json gaps = nlohmann::ordered_json::array();
    for (const auto& g : schedule.gaps()) gaps.push_back({{"t_start", g.t_start}, {"t_end", g.t_end}, {"cue", g.cue}});
    notes["guided_recording"]["gaps"] = std::move(gaps);
    notes["guided_recording"]["completed"] = schedule.done();
    io::rewrite_recording_notes(out_path, notes.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  }

  // The labels moved to the sEMG's onsets; the file written anew (whole,
  // to a temporary name first), its notes saying so.
  std::vector<signal::OnsetChange> refine() {
    io::Recording r = io::read_recording(out_path);
    if (!r.labels || !r.emg) return {};
    signal::OnsetOptions opt = o.onsets;
    opt.rest_label = label_index[0];  // the protocol's classes start with the rest
    auto changes = signal::refine_onsets(*r.emg, *r.labels, opt);
    nlohmann::ordered_json notes = nlohmann::ordered_json::parse(r.notes);
    nlohmann::ordered_json moved = nlohmann::ordered_json::array();
    for (const auto& c : changes)
      moved.push_back({{"interval", c.interval}, {"refined", c.refined}, {"start_shift_s", c.start_shift_s}, {"end_shift_s", c.end_shift_s},
                       {"reason", c.reason}});
    notes["guided_recording"]["labels"] = "cues, onsets refined from the sEMG energy";
    notes["guided_recording"]["onsets"] = std::move(moved);
    r.notes = notes.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    io::write_recording(out_path, r);
    return changes;
  }

  const char* stream_name(StreamRole r) const { return r == StreamRole::emg ? "emg" : r == StreamRole::hand_imu ? "hand_imu" : "forearm_imu"; }

  // Moves what the readers have delivered into the blocks.
  void collect(double now) {
    {
      std::lock_guard lock(inbox.mutex);
      for (auto& in : inputs) in->collect();
      inbox.changed = false;
    }
    for (std::size_t k = 0; k < inputs.size(); ++k) {
      LiveInput& in = *inputs[k];
      Block& b = blocks[k];
      const bool emg = in.role() == StreamRole::emg;
      while (!in.empty()) {
        const double t = emg ? in.front_emg().t : in.front_imu().motion.t;
        const bool usable = t > last_t[k] && (emg || in.front_imu().has_quat);
        if (usable) {
          last_t[k] = t;
          b.t.push_back(t);
          if (emg) {
            const Eigen::VectorXf& x = in.front_emg().channels;
            for (int c = 0; c < o.emg_channels; ++c) {
              b.emg.push_back(x[c]);
              energy_ring[energy_at * std::size_t(o.emg_channels) + std::size_t(c)] = x[c];
            }
            energy_at = (energy_at + 1) % (energy_ring.size() / std::size_t(o.emg_channels));
            energy_filled = std::min(energy_filled + 1, energy_ring.size() / std::size_t(o.emg_channels));
          } else {
            const ImuReading& r = in.front_imu();
            b.acc.insert(b.acc.end(), r.motion.acc.data(), r.motion.acc.data() + 3);
            b.gyro.insert(b.gyro.end(), r.motion.gyro.data(), r.motion.gyro.data() + 3);
            const Eigen::Vector4d wxyz = r.quat.wxyz();
            b.quat.insert(b.quat.end(), wxyz.data(), wxyz.data() + 4);
          }
          ++in_period[k];
          // Arrival, not the sample's mapped time: a device clock still being
          // mapped (a new connection) must not look like a silence.
          last_seen[k] = now;
        } else {
          ++dropped;
        }
        in.pop_front();
      }
    }
  }

  // Writes the blocks (the writer keeps a second's worth, then flushes it).
  void write() {
    for (std::size_t k = 0; k < inputs.size(); ++k) {
      Block& b = blocks[k];
      if (b.t.empty()) continue;
      const Eigen::Index n = Eigen::Index(b.t.size());
      if (inputs[k]->role() == StreamRole::emg) {
        writer->append_emg(b.t, Eigen::Map<const io::Rows<float>>(b.emg.data(), n, o.emg_channels));
      } else {
        writer->append_imu(stream_name(inputs[k]->role()), b.t, Eigen::Map<const io::Rows<double>>(b.acc.data(), n, 3),
                          Eigen::Map<const io::Rows<double>>(b.gyro.data(), n, 3), Eigen::Map<const io::Rows<double>>(b.quat.data(), n, 4));
      }
      written[k] += long(n);
      b.clear();
    }
  }

  void write_labels() {
    const auto labels = schedule.take_labels();
    if (labels.empty()) return;
    std::vector<double> a, z;
    std::vector<int> g;
    for (const auto& l : labels) {
      a.push_back(l.t_start);
      z.push_back(l.t_end);
      g.push_back(label_index[std::size_t(l.label)]);
    }
    writer->append_labels(a, z, g);
  }

  // Which stream is silent, or "" when every one delivers.
  std::string silent(double now) const {
    std::string who;
    for (std::size_t k = 0; k < inputs.size(); ++k)
      if (last_seen[k] < 0 || now - last_seen[k] > o.pause_after_s) who += (who.empty() ? "" : ", ") + std::string(stream_name(inputs[k]->role()));
    return who.empty() ? who : who + " silent";
  }

  // Every stream has delivered up to here (host time of the oldest newest arrival).
  double data_until() const {
    double t = 1e300;
    for (double s : last_seen) t = std::min(t, s < 0 ? -1e300 : s);
    return t;
  }

  void energy(std::span<float> out) const {
    const std::size_t c = std::size_t(o.emg_channels);
    const std::size_t n = energy_filled;
    // RMS about each channel's mean: an electrode's offset is no energy.
    for (std::size_t ch = 0; ch < c && ch < out.size(); ++ch) {
      double s = 0, s2 = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const double v = energy_ring[i * c + ch];
        s += v;
        s2 += v * v;
      }
      out[ch] = n ? float(std::sqrt(std::max(0.0, s2 / double(n) - (s / double(n)) * (s / double(n))))) : 0.0f;
    }
  }

  SessionStatus status(double now, double period) {
    SessionStatus st;
    st.now = now;
    st.period_s = period;
    for (std::size_t k = 0; k < inputs.size(); ++k) {
      StreamStatus s;
      s.role = inputs[k]->role();
      s.name = inputs[k]->name();
      s.live = true;
      s.counters = inputs[k]->counters();
      s.samples_in_period = in_period[k];
      in_period[k] = 0;
      st.streams.push_back(std::move(s));
    }
    return st;
  }
};

GuidedRecorder::GuidedRecorder(GuidedProtocol protocol, const GuidedStreams& streams, const std::filesystem::path& out,
                               GuidedRecorderOptions options) {
  if (streams.emg.empty()) throw ConfigError("a guided recording needs the sEMG stream");
  if (options.emg_channels < 1 || options.emg_channels > 1024) throw ConfigError("a guided recording: emg_channels must be 1..1024");
  if (!(options.emg_rate_hz > 0 && options.emg_rate_hz <= 100000) || !(options.imu_rate_hz > 0 && options.imu_rate_hz <= 100000))
    throw ConfigError("a guided recording: the sEMG and IMU rates must lie in (0, 100000] Hz");
  if (!(options.pause_after_s > 0 && options.pause_after_s <= 60)) throw ConfigError("a guided recording: pause_after_s must lie in (0, 60] s");
  impl_ = std::make_unique<Impl>(std::move(protocol), streams, out, std::move(options));
}

GuidedRecorder::~GuidedRecorder() = default;

GuidedResult GuidedRecorder::run(const std::atomic<bool>* stop) {
  Impl& m = *impl_;
  for (auto& in : m.inputs) in->start();
  GuidedResult result;
  double last_cue_sent = -1, last_status = m.inbox.now();
  std::string last_message;
  const auto show = [&](double now, const std::string& why) {
    const ConsoleCue c = m.schedule.cue(now, why);
    if (console_) console_->publish_cue(c);
    if (on_cue_) on_cue_(c);
    last_cue_sent = now;
  };
  show(m.inbox.now(), "");
  try {
    while (!m.schedule.done() && !(stop && stop->load())) {
      std::vector<std::string> messages;
      {
        std::unique_lock lock(m.inbox.mutex);
        m.inbox.news.wait_for(lock, std::chrono::milliseconds(20), [&] { return m.inbox.changed; });
        messages.swap(m.inbox.messages);
      }
      for (auto& msg : messages) {  // outside the lock: the readers never wait for the terminal
        if (on_message_) on_message_(msg);
        result.messages.push_back(std::move(msg));
      }
      const double now = m.inbox.now();
      m.collect(now);
      m.write();
      const std::string why = m.silent(now);
      const bool changed = m.schedule.update(now, m.data_until());
      m.write_labels();
      if (changed || (why != last_message && m.schedule.paused()) || now - last_cue_sent >= 0.25) show(now, why);
      last_message = why;
      if (console_ && m.energy_filled > 0) {
        m.energy(m.rms);
        console_->publish_energy(now, m.rms);
      }
      if (now - last_status >= 1.0) {
        if (console_) console_->publish_links(m.status(now, now - last_status));
        else m.status(now, now - last_status);
        last_status = now;
      }
    }
    for (auto& in : m.inputs) in->stop();
    m.collect(m.inbox.now());
    m.write();
    m.write_labels();
  } catch (...) {
    for (auto& in : m.inputs) in->stop();
    try {  // what was written stays readable; the first error is the one reported
      m.writer->close();
      m.rewrite_notes();
    } catch (...) {
    }
    throw;
  }
  result.completed = m.schedule.done();
  show(m.inbox.now(), "");
  m.writer->close();
  m.rewrite_notes();
  if (m.o.refine_onsets) result.onsets = m.refine();
  for (std::size_t k = 0; k < m.inputs.size(); ++k) {
    const StreamRole r = m.inputs[k]->role();
    (r == StreamRole::emg ? result.emg_samples : r == StreamRole::hand_imu ? result.hand_imu_samples : result.forearm_imu_samples) = m.written[k];
  }
  result.dropped = m.dropped;
  result.labels = m.schedule.labels();
  result.gaps = m.schedule.gaps();
  return result;
}

}  // namespace midhmi::online
