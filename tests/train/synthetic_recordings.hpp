#pragma once
// Small recordings built in memory for the dataset and trainer tests: a
// label per segment, sEMG whose values say where they come from, or whose
// active channel says the gesture.
#include <cmath>
#include <string>
#include <vector>

#include "midhmi/core/random.hpp"
#include "midhmi/io/recording.hpp"

namespace midhmi::train::synthetic {

struct Segment {
  int gesture;
  double seconds;
};

/// Rest and two gestures, the classes of most trainer tests.
inline const std::vector<std::string> kNames = {"Re", "A", "B"};
/// Each gesture twice between rests, 2 s a segment: 16 s.
inline const std::vector<Segment> kSegments = {{0, 2}, {1, 2}, {0, 2}, {2, 2}, {0, 2}, {1, 2}, {0, 2}, {2, 2}};

/// Labels from consecutive segments; sEMG sample k of channel c is
/// `(c + 1) * (k + 1) * scale`, so that a copied sample names its origin.
inline io::Recording ramp_recording(const std::vector<Segment>& segments, const std::vector<std::string>& names, int channels,
                                    double rate_hz, double scale = 1.0, const std::string& session = "s1") {
  io::Recording r;
  r.subject = "T01";
  r.session = session;
  io::LabelStream labels;
  labels.names = names;
  double t = 0;
  for (const auto& s : segments) {
    labels.t_start.push_back(t);
    labels.t_end.push_back(t + s.seconds);
    labels.gesture.push_back(s.gesture);
    t += s.seconds;
  }
  r.labels = labels;
  io::EmgStream emg;
  emg.rate_hz = rate_hz;
  const auto n = std::size_t(std::lround(t * rate_hz));
  emg.t.resize(n);
  emg.data.resize(Eigen::Index(n), channels);
  for (std::size_t k = 0; k < n; ++k) {
    emg.t[k] = double(k) / rate_hz;
    for (int c = 0; c < channels; ++c) emg.data(Eigen::Index(k), c) = float((c + 1) * double(k + 1) * scale);
  }
  r.emg = std::move(emg);
  return r;
}

/// Noise whose amplitude is high on channel `gesture` and low elsewhere:
/// each gesture has its own active channel, an easy problem any working
/// classifier solves. A force stream follows the activity (newtons).
inline io::Recording active_channel_recording(const std::vector<Segment>& segments, const std::vector<std::string>& names,
                                              int channels, double rate_hz, std::uint64_t seed,
                                              const std::string& session = "s1") {
  io::Recording r = ramp_recording(segments, names, channels, rate_hz, 1.0, session);
  Rng rng(seed);
  io::ForceStream force;
  force.rate_hz = rate_hz;
  for (std::size_t k = 0; k < r.emg->size(); ++k) {
    const double t = r.emg->t[k];
    const int g = r.labels->at(t);
    const double level = g > 0 ? 1.0 + 0.5 * std::sin(t) : 0.0;  // the grasp force wanders
    for (int c = 0; c < channels; ++c)
      r.emg->data(Eigen::Index(k), c) = float(rng.normal() * (c == g ? 20.0 * (1.0 + level) : 2.0));
    force.t.push_back(t);
    force.value.push_back(5.0 * level);
  }
  r.force = std::move(force);
  return r;
}

}  // namespace midhmi::train::synthetic
