#include "midhmi/train/dataset.hpp"

#include <cmath>

#include "midhmi/core/error.hpp"
#include "midhmi/io/recording_file.hpp"
#include "midhmi/train/session_range.hpp"

namespace midhmi::train {
namespace {

// What a spilled session keeps in memory: its names, rate and gaps, and
// its channel count (emg of 0 rows).
std::shared_ptr<const signal::AlignedSession> names_only(const signal::AlignedSession& a) {
  auto out = std::make_shared<signal::AlignedSession>();
  out->subject = a.subject;
  out->session = a.session;
  out->rate_hz = a.rate_hz;
  out->gesture_names = a.gesture_names;
  out->gaps = a.gaps;
  out->emg.resize(0, a.emg.cols());
  return out;
}

// The first `channels` columns of `rows` mapped so that a session's own range becomes `to`.
void map_channels(io::Rows<float>& rows, Eigen::Index channels, const signal::EmgRange& to, const signal::EmgRange& own) {
  for (Eigen::Index c = 0; c < channels; ++c) {
    const double gain = (to.max[c] - to.min[c]) / (own.max[c] - own.min[c]);
    rows.col(c) = ((rows.col(c).cast<double>().array() - own.min[c]) * gain + to.min[c]).cast<float>().matrix();
  }
}

// A session's sEMG mapped per channel so that its own range becomes `to`:
// a mapped copy in memory, or rewritten in place in the scratch file.
void map_range(SessionData& s, const signal::EmgRange& to, const signal::EmgRange& own) {
  if (!s.spilled) {
    auto mapped = std::make_shared<signal::AlignedSession>(*s.aligned);
    map_channels(mapped->emg, mapped->emg.cols(), to, own);
    s.aligned = mapped;
    return;
  }
  const SpilledRows& r = *s.spilled;
  for_each_row_block(r, 0, [&](std::size_t first, io::Rows<float>& block) {
    map_channels(block, r.layout.channels, to, own);
    r.file->write(r.offset_of(first), block.data(), std::size_t(block.size()));
  });
}

}  // namespace

std::size_t session_samples(const SessionData& s) noexcept { return s.spilled ? s.spilled->rows : s.aligned->size(); }

void session_rows(const SessionData& s, std::size_t first, std::size_t count, io::Rows<float>& out) {
  if (s.spilled) read_rows(*s.spilled, first, count, out);
  else copy_rows(*s.aligned, first, count, out);
}

Dataset build_dataset(const std::vector<const io::Recording*>& train, const std::vector<const io::Recording*>& validation,
                      const std::vector<const io::Recording*>& test, const std::vector<std::string>& sources,
                      const DatasetOptions& o, double validation_tail) {
  const auto inputs = [](const std::vector<const io::Recording*>& rs) {
    std::vector<RecordingInput> out;
    for (const io::Recording* r : rs) out.push_back({r, {}});
    return out;
  };
  return build_dataset_of(inputs(train), inputs(validation), inputs(test), sources, o, validation_tail);
}

Dataset build_dataset_of(const std::vector<RecordingInput>& train, const std::vector<RecordingInput>& validation,
                         const std::vector<RecordingInput>& test, const std::vector<std::string>& sources,
                         const DatasetOptions& o, double validation_tail) {
  if (train.empty()) throw InputError("no training recordings");
  Dataset d;
  std::size_t next = 0;
  std::string first_source;
  signal::WindowOptions wo;
  wo.exclude_straddling = o.exclude_straddling;
  // One recording at a time: aligned, checked against the first, cut into
  // windows and, with a scratch file, spilled before the next is aligned.
  for (auto [recs, split] : {std::pair{&train, &d.train}, std::pair{&validation, &d.validation}, std::pair{&test, &d.test}}) {
    for (const RecordingInput& in : *recs) {
      io::Recording reread;  // the whole recording, for this iteration only
      if (!in.sample_file.empty()) reread = io::read_recording(in.sample_file);
      const io::Recording* r = in.sample_file.empty() ? in.recording : &reread;
      SessionData s;
      s.source = next < sources.size() ? sources[next] : r->subject + "/" + r->session;
      ++next;
      if (r->emg) s.layout = r->emg->layout;
      auto aligned = std::make_shared<const signal::AlignedSession>(signal::align_session(*r, o.align, s.source));
      if (first_source.empty()) {
        first_source = s.source;
        d.channels = aligned->channels();
        d.rate_hz = aligned->rate_hz;
        d.classes = aligned->gesture_names;
        if (d.classes.empty()) throw InputError(s.source + ": no labels (stream 'labels') to train the gesture network on");
        d.samples = signal::window_samples(o.timing, d.rate_hz);
        wo.samples = d.samples;
      }
      if (aligned->channels() != d.channels)
        throw InputError(s.source + ": " + std::to_string(aligned->channels()) + " sEMG channels, " + first_source + " has " +
                         std::to_string(d.channels));
      if (std::abs(aligned->rate_hz - d.rate_hz) > 1e-6 * d.rate_hz)
        throw InputError(s.source + ": sEMG at " + std::to_string(aligned->rate_hz) + " Hz, " + first_source + " at " +
                         std::to_string(d.rate_hz) + " Hz");
      if (aligned->gesture_names != d.classes) throw InputError(s.source + ": its gesture names differ from those of " + first_source);
      s.windows = signal::make_windows(*aligned, wo);
      if (o.scratch) {
        s.spilled = std::make_shared<const SpilledRows>(spill_rows(*aligned, o.scratch));
        s.aligned = names_only(*aligned);
      } else {
        s.aligned = std::move(aligned);
      }
      split->push_back(std::move(s));
    }
  }
  if (d.validation.empty() && validation_tail > 0) {
    if (!(validation_tail < 1)) throw ConfigError("the validation tail must be a fraction below 1");
    for (auto& s : d.train) {
      SessionData tail{s.source + " (tails)", s.layout, s.aligned, s.spilled, {}};
      std::vector<signal::Window> head;
      // Runs of windows of one label, consecutive in time: each gives the
      // last fraction of its windows to validation, and keeps for training
      // only windows that end before the first of those begins.
      std::size_t b = 0;
      while (b < s.windows.size()) {
        std::size_t e = b + 1;
        while (e < s.windows.size() && s.windows[e].gesture == s.windows[b].gesture &&
               s.windows[e].first - s.windows[e - 1].first <= std::size_t(d.samples.step))
          ++e;
        const std::size_t n_tail = std::size_t(std::lround(double(e - b) * validation_tail));
        const std::size_t cut = e - n_tail;
        for (std::size_t i = b; i < e; ++i) {
          if (i >= cut) tail.windows.push_back(s.windows[i]);
          else if (cut == e || s.windows[i].first + std::size_t(d.samples.length) <= s.windows[cut].first) head.push_back(s.windows[i]);
        }
        b = e;
      }
      s.windows = std::move(head);
      d.validation.push_back(std::move(tail));
    }
  }
  std::vector<const SessionData*> fit_on;
  for (const auto& s : d.train) fit_on.push_back(&s);
  signal::EmgRangeOptions range = o.range;
  range.skip_samples = std::size_t(o.align.preprocessing.settling_samples());
  d.range = fit_session_range(fit_on, range);
  if (o.per_recording_range) {
    // A session's own range onto the split's; its validation tails share the mapped session.
    for (auto& s : d.train) {
      const std::shared_ptr<const signal::AlignedSession> original = s.aligned;
      const signal::EmgRange own = fit_session_range({&s}, range);
      map_range(s, d.range, own);
      for (auto& v : d.validation)
        if (v.aligned == original) v.aligned = s.aligned;
    }
  }
  if (all_windows(d.train).empty()) throw InputError("the training recordings hold no complete labelled window");
  return d;
}

std::vector<WindowRef> all_windows(const std::vector<SessionData>& split) {
  std::vector<WindowRef> out;
  for (const auto& s : split)
    for (std::size_t w = 0; w < s.windows.size(); ++w) out.push_back({&s, w});
  return out;
}

void fill_batch(const std::vector<WindowRef>& windows, std::size_t begin, std::size_t end, const nn::train::BatchLayout& l,
                nn::Mat<float>& emg, nn::Mat<float>& quat) {
  const int c = windows[begin].session->aligned->channels();
  const RowLayout rl{c};
  emg.setZero(c, l.cols());
  quat.setZero(4, l.cols());
  io::Rows<float> rows;
  for (std::size_t i = begin; i < end; ++i) {
    const WindowRef& w = windows[i];
    const signal::Window& win = w.session->windows[w.window];
    const int n = int(i - begin);
    session_rows(*w.session, win.first, std::size_t(l.t), rows);
    emg.middleCols(l.first(n), l.t) = rows.leftCols(c).transpose();
    // Without a wrist stream (sEMG-only networks) the quaternion columns are zero.
    quat.middleCols(l.first(n), l.t) = rows.middleCols(rl.wrist(), 4).transpose();
  }
}

std::vector<long> class_counts(const std::vector<WindowRef>& windows, std::size_t classes) {
  std::vector<long> n(classes, 0);
  for (const auto& w : windows) {
    const int g = w.session->windows[w.window].gesture;
    if (g >= 0 && std::size_t(g) < classes) ++n[std::size_t(g)];
  }
  return n;
}

}  // namespace midhmi::train
