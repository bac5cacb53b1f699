#include "midhmi/train/dataset.hpp"

#include <cmath>

#include "midhmi/core/error.hpp"

namespace midhmi::train {
namespace {

std::vector<SessionData> align_split(const std::vector<const io::Recording*>& recs, const std::vector<std::string>& sources,
                                     std::size_t& next_source, const DatasetOptions& o) {
  std::vector<SessionData> out;
  for (const io::Recording* r : recs) {
    SessionData d;
    d.source = next_source < sources.size() ? sources[next_source] : r->subject + "/" + r->session;
    if (r->emg) d.layout = r->emg->layout;
    ++next_source;
    d.aligned = std::make_shared<const signal::AlignedSession>(signal::align_session(*r, o.align, d.source));
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace

Dataset build_dataset(const std::vector<const io::Recording*>& train, const std::vector<const io::Recording*>& validation,
                      const std::vector<const io::Recording*>& test, const std::vector<std::string>& sources,
                      const DatasetOptions& o, double validation_tail) {
  if (train.empty()) throw InputError("no training recordings");
  Dataset d;
  std::size_t next = 0;
  d.train = align_split(train, sources, next, o);
  d.validation = align_split(validation, sources, next, o);
  d.test = align_split(test, sources, next, o);
  const SessionData& first = d.train.front();
  d.channels = first.aligned->channels();
  d.rate_hz = first.aligned->rate_hz;
  d.classes = first.aligned->gesture_names;
  if (d.classes.empty()) throw InputError(first.source + ": no labels (stream 'labels') to train the gesture network on");
  d.samples = signal::window_samples(o.timing, d.rate_hz);
  signal::WindowOptions wo;
  wo.samples = d.samples;
  wo.exclude_straddling = o.exclude_straddling;
  for (auto* split : {&d.train, &d.validation, &d.test}) {
    for (auto& s : *split) {
      if (s.aligned->channels() != d.channels)
        throw InputError(s.source + ": " + std::to_string(s.aligned->channels()) + " sEMG channels, " + first.source + " has " +
                         std::to_string(d.channels));
      if (std::abs(s.aligned->rate_hz - d.rate_hz) > 1e-6 * d.rate_hz)
        throw InputError(s.source + ": sEMG at " + std::to_string(s.aligned->rate_hz) + " Hz, " + first.source + " at " +
                         std::to_string(d.rate_hz) + " Hz");
      if (s.aligned->gesture_names != d.classes)
        throw InputError(s.source + ": its gesture names differ from those of " + first.source);
      s.windows = signal::make_windows(*s.aligned, wo);
    }
  }
  if (d.validation.empty() && validation_tail > 0) {
    if (!(validation_tail < 1)) throw ConfigError("the validation tail must be a fraction below 1");
    for (auto& s : d.train) {
      SessionData tail{s.source + " (tails)", s.layout, s.aligned, {}};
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
  std::vector<const signal::AlignedSession*> fit_on;
  for (const auto& s : d.train) fit_on.push_back(s.aligned.get());
  signal::EmgRangeOptions range = o.range;
  range.skip_samples = std::size_t(o.align.preprocessing.settling_samples());
  d.range = signal::fit_emg_range(fit_on, range);
  if (o.per_recording_range) {
    // A session's own range onto the split's; its validation tails share the mapped session.
    for (auto& s : d.train) {
      const std::shared_ptr<const signal::AlignedSession> original = s.aligned;
      const signal::EmgRange own = signal::fit_emg_range({original.get()}, range);
      auto mapped = std::make_shared<signal::AlignedSession>(*original);
      for (Eigen::Index c = 0; c < mapped->emg.cols(); ++c) {
        const double gain = (d.range.max[c] - d.range.min[c]) / (own.max[c] - own.min[c]);
        mapped->emg.col(c) = ((mapped->emg.col(c).cast<double>().array() - own.min[c]) * gain + d.range.min[c]).cast<float>().matrix();
      }
      s.aligned = mapped;
      for (auto& v : d.validation)
        if (v.aligned == original) v.aligned = mapped;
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
  emg.setZero(c, l.cols());
  quat.setZero(4, l.cols());
  for (std::size_t i = begin; i < end; ++i) {
    const WindowRef& w = windows[i];
    const signal::Window& win = w.session->windows[w.window];
    const int n = int(i - begin);
    emg.middleCols(l.first(n), l.t) = w.session->aligned->emg.block(Eigen::Index(win.first), 0, l.t, c).transpose();
    // Without a wrist stream (sEMG-only networks) the quaternion rows stay zero.
    if (w.session->aligned->wrist.rows() > 0)
      quat.middleCols(l.first(n), l.t) = w.session->aligned->wrist.block(Eigen::Index(win.first), 0, l.t, 4).transpose();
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
