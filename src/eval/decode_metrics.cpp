#include "midhmi/eval/decode_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "midhmi/core/error.hpp"
#include "midhmi/core/rest_class.hpp"
#include "midhmi/core/statistics.hpp"
#include "midhmi/geometry/interpolation.hpp"
#include "midhmi/signal/metrics.hpp"

namespace midhmi::eval {
namespace {

// Linear interpolation of a sampled series at t; false outside it.
bool interpolate(const std::vector<double>& t, const std::vector<double>& v, double at, double& out) {
  if (t.empty() || at < t.front() || at > t.back()) return false;
  const auto it = std::upper_bound(t.begin(), t.end(), at);
  const std::size_t j = std::size_t(std::min<std::ptrdiff_t>(it - t.begin(), std::ptrdiff_t(t.size()) - 1));
  const std::size_t i = j == 0 ? 0 : j - 1;
  const double a = t[j] > t[i] ? (at - t[i]) / (t[j] - t[i]) : 0.0;
  out = (1 - a) * v[i] + a * v[j];
  return true;
}

constexpr double grasp_release_tolerance_s = 0.2;

ForceFit fit(const std::vector<double>& truth, const std::vector<double>& est) {
  ForceFit f;
  f.windows = long(truth.size());
  if (truth.empty()) return f;
  const Eigen::Map<const Eigen::VectorXd> y(truth.data(), Eigen::Index(truth.size())), p(est.data(), Eigen::Index(est.size()));
  f.r2 = signal::r2(y, p);
  f.rmse = signal::rmse(y, p);
  return f;
}

}  // namespace

DecodedWindow DecodedWindow::of(const DecoderOutput& o) {
  DecodedWindow w;
  w.t = o.t;
  w.window = o.window;
  w.valid = o.valid;
  w.gesture_valid = o.gesture_valid;
  w.predicted = o.predicted;
  w.gesture = o.gesture;
  w.force_estimate = o.force_estimate;
  w.grip_force = o.grip_force;
  w.has_pose = o.has_pose;
  w.pose_valid = o.pose_valid;
  w.position = o.hand_position;
  w.orientation = o.hand_orientation;
  w.target = o.robot_position;
  return w;
}

DecodeMetrics decode_metrics(const io::Recording& r, const std::vector<DecodedWindow>& decoded,
                             const std::vector<std::string>& classes, double window_length_s, double grasp_onset_s) {
  DecodeMetrics m;
  m.grasp_onset_s = grasp_onset_s;
  m.classes = classes;
  const std::size_t k = classes.size();
  m.confusion.assign(k, std::vector<long>(k, 0));
  // Recording label index -> model class index, by name.
  std::vector<int> to_class;
  if (r.labels) {
    for (const auto& name : r.labels->names) {
      const auto it = std::find(classes.begin(), classes.end(), name);
      to_class.push_back(it == classes.end() ? -1 : int(it - classes.begin()));
    }
  }
  auto truth_at = [&](double t) {
    if (!r.labels) return -1;
    const int g = r.labels->at(t);
    return g < 0 ? -1 : to_class[std::size_t(g)];
  };
  long right_raw = 0, right_deb = 0;
  struct Series {
    std::vector<double> truth, estimate, command;
  };
  std::map<std::string, Series> force;
  Series all, session;
  for (const auto& w : decoded) {
    if (w.window < 0) continue;
    ++m.windows;
    m.valid_windows += w.valid;
    if (!w.gesture_valid) continue;
    ++m.gesture_windows;
    const double centre = w.t - window_length_s / 2;
    const int g = truth_at(centre);
    if (g < 0) continue;
    ++m.labelled_windows;
    right_raw += w.predicted == g;
    right_deb += w.gesture == g;
    ++m.confusion[std::size_t(g)][std::size_t(w.gesture)];
    double f = 0;
    if (!r.force || !interpolate(r.force->t, r.force->value, centre, f)) continue;
    session.truth.push_back(f);
    session.command.push_back(w.grip_force);
    // Force of a grasp, where the decoder also decided that grasp (it estimates that grasp's force).
    if (is_rest_class(classes[std::size_t(g)]) || w.gesture != g) continue;
    for (Series* x : {&force[classes[std::size_t(g)]], &all}) {
      x->truth.push_back(f);
      x->estimate.push_back(w.force_estimate);
      x->command.push_back(w.grip_force);
    }
  }
  if (m.labelled_windows) {
    m.ca_raw = double(right_raw) / double(m.labelled_windows);
    m.ca_debounced = double(right_deb) / double(m.labelled_windows);
  }
  for (const auto& [name, v] : force) {
    m.force[name] = fit(v.truth, v.estimate);
    m.grip[name] = fit(v.truth, v.command);
  }
  m.force_all = fit(all.truth, all.estimate);
  m.grip_all = fit(all.truth, all.command);
  m.grip_session = fit(session.truth, session.command);

  // Transition delays: from each label onset to the debounced gesture's first change to it.
  std::vector<double> delays;
  if (r.labels) {
    for (std::size_t i = 1; i < r.labels->size(); ++i) {
      const int g = to_class[std::size_t(r.labels->gesture[i])];
      if (g < 0 || r.labels->gesture[i] == r.labels->gesture[i - 1]) continue;
      ++m.transitions;
      const double onset = r.labels->t_start[i], end = r.labels->t_end[i];
      bool found = false;
      for (const auto& w : decoded) {
        if (w.window < 0 || w.t < onset || w.t >= end) continue;
        if (w.gesture == g) {
          delays.push_back(w.t - onset);
          found = true;
          break;
        }
      }
      if (!found) ++m.missed_transitions;
    }
  }
  if (!delays.empty()) {
    for (double d : delays) m.mean_delay_s += d / double(delays.size());
    m.median_delay_s = median(delays);
  }

  // Online grasp success (the paper's table): the debounced gesture is the
  // grasp within grasp_onset_s of the label's onset and holds until its
  // release; letting go up to grasp_release_tolerance_s early is no failure (the
  // muscles relax before the labelled release, and a robot hand that opens
  // then drops nothing the person still holds).
  if (r.labels) {
    for (std::size_t i = 0; i < r.labels->size(); ++i) {
      const int g = to_class[std::size_t(r.labels->gesture[i])];
      if (g < 0 || is_rest_class(classes[std::size_t(g)])) continue;
      const double onset = r.labels->t_start[i], release = r.labels->t_end[i];
      GraspOutcome& o = m.grasp_success[classes[std::size_t(g)]];
      ++o.attempts;
      bool caught = false, held = true;
      for (const auto& w : decoded) {
        if (w.window < 0 || w.t < onset || w.t > release - grasp_release_tolerance_s) continue;
        if (!caught) {
          if (w.t > onset + grasp_onset_s) break;
          caught = w.gesture == g;
        } else if (w.gesture != g) {
          held = false;
          break;
        }
      }
      o.successes += caught && held;
    }
  }

  // Smoothness while a grasp is held: the windows from onset + grasp_onset_s
  // to the release (less the tolerance) in which the decoder holds that
  // grasp, in runs of consecutive windows.
  if (r.labels) {
    long changes = 0, jerk_n = 0, target_jerk_n = 0;
    double jerk_sq = 0, target_jerk_sq = 0;
    for (std::size_t i = 0; i < r.labels->size(); ++i) {
      const int g = to_class[std::size_t(r.labels->gesture[i])];
      if (g < 0 || is_rest_class(classes[std::size_t(g)])) continue;
      const double from = r.labels->t_start[i] + grasp_onset_s, to = r.labels->t_end[i] - grasp_release_tolerance_s;
      std::vector<const DecodedWindow*> run;
      const auto close_run = [&] {
        for (std::size_t k = 1; k < run.size(); ++k) {
          changes += std::abs(run[k]->grip_force - run[k - 1]->grip_force) > 0.01;
          m.held_s += run[k]->t - run[k - 1]->t;
        }
        for (std::size_t k = 3; k < run.size(); ++k) {
          const double dt = (run[k]->t - run[k - 3]->t) / 3;
          if (!(dt > 0)) continue;
          const double j = (run[k]->grip_force - 3 * run[k - 1]->grip_force + 3 * run[k - 2]->grip_force - run[k - 3]->grip_force) /
                           (dt * dt * dt);
          jerk_sq += j * j;
          ++jerk_n;
          if (run[k]->has_pose && run[k - 3]->pose_valid) {
            const Eigen::Vector3d tj = (run[k]->target - 3 * run[k - 1]->target + 3 * run[k - 2]->target - run[k - 3]->target) / (dt * dt * dt);
            target_jerk_sq += tj.squaredNorm();
            ++target_jerk_n;
          }
        }
        run.clear();
      };
      for (const auto& w : decoded) {
        if (w.window < 0 || w.t < from || w.t > to) continue;
        if (w.gesture == g && w.gesture_valid) run.push_back(&w);
        else close_run();
      }
      close_run();
    }
    if (m.held_s > 0) m.grip_changes_per_s = double(changes) / m.held_s;
    if (jerk_n) m.grip_jerk_rms = std::sqrt(jerk_sq / double(jerk_n));
    if (target_jerk_n) m.target_jerk_rms = std::sqrt(target_jerk_sq / double(target_jerk_n));
  }

  // Pose against motion capture: displacements from the first valid output.
  if (r.mocap && r.mocap->size() > 1) {
    std::vector<double> mt = r.mocap->t, px, py, pz;
    for (Eigen::Index i = 0; i < r.mocap->position.rows(); ++i) {
      px.push_back(r.mocap->position(i, 0));
      py.push_back(r.mocap->position(i, 1));
      pz.push_back(r.mocap->position(i, 2));
    }
    bool have_start = false;
    Eigen::Vector3d est0, target0, mocap0, last_error = Eigen::Vector3d::Zero(), last_target_error = Eigen::Vector3d::Zero();
    double t0 = 0, t_last = 0, sum_sq = 0, target_sum_sq = 0;
    std::vector<double> angles;
    for (const auto& w : decoded) {
      if (!w.pose_valid) continue;
      Eigen::Vector3d mp;
      if (!interpolate(mt, px, w.t, mp.x()) || !interpolate(mt, py, w.t, mp.y()) || !interpolate(mt, pz, w.t, mp.z())) continue;
      if (!have_start) {
        est0 = w.position;
        target0 = w.target;
        mocap0 = mp;
        t0 = w.t;
        have_start = true;
      }
      last_error = (w.position - est0) - (mp - mocap0);
      sum_sq += last_error.squaredNorm();
      last_target_error = (w.target - target0) - (mp - mocap0);
      target_sum_sq += last_target_error.squaredNorm();
      t_last = w.t;
      ++m.pose_samples;
      // Orientation: slerp of motion capture at t.
      const auto it = std::upper_bound(mt.begin(), mt.end(), w.t);
      const std::size_t j = std::size_t(std::min<std::ptrdiff_t>(it - mt.begin(), std::ptrdiff_t(mt.size()) - 1)), i = j ? j - 1 : 0;
      const auto& q = r.mocap->quat;
      const Quatd qi = Quatd::from_wxyz(q(Eigen::Index(i), 0), q(Eigen::Index(i), 1), q(Eigen::Index(i), 2), q(Eigen::Index(i), 3));
      const Quatd qj = Quatd::from_wxyz(q(Eigen::Index(j), 0), q(Eigen::Index(j), 1), q(Eigen::Index(j), 2), q(Eigen::Index(j), 3));
      const double a = mt[j] > mt[i] ? (w.t - mt[i]) / (mt[j] - mt[i]) : 0.0;
      angles.push_back(angular_distance(w.orientation, slerp(qi, qj, a)) * 180 / 3.14159265358979323846);
    }
    if (m.pose_samples) {
      m.position_rmse_m = std::sqrt(sum_sq / double(m.pose_samples));
      m.target_rmse_m = std::sqrt(target_sum_sq / double(m.pose_samples));
      if (t_last > t0) {
        m.position_drift_m_per_min = last_error.norm() / (t_last - t0) * 60.0;
        m.target_drift_m_per_min = last_target_error.norm() / (t_last - t0) * 60.0;
      }
      for (double a : angles) m.orientation_error_deg += a / double(angles.size());
      m.orientation_p95_deg = percentile_in_place(angles, 0.95);
    }
  }
  return m;
}

nlohmann::json DecodeMetrics::to_json() const {
  const auto fit_json = [](const ForceFit& x) { return nlohmann::json{{"windows", x.windows}, {"R2", x.r2}, {"RMSE_N", x.rmse}}; };
  nlohmann::json f = nlohmann::json::object(), c = nlohmann::json::object(), f_alias = nlohmann::json::object();
  for (const auto& [name, x] : force) {
    f[name] = fit_json(x);
    f_alias[name] = {{"windows", x.windows}, {"r2", x.r2}, {"rmse_n", x.rmse}};
  }
  for (const auto& [name, x] : grip) c[name] = fit_json(x);
  nlohmann::json g = nlohmann::json::object();
  for (const auto& [name, x] : grasp_success) g[name] = {{"attempts", x.attempts}, {"successes", x.successes}};
  nlohmann::json j = {{"windows", windows},
                      {"valid_windows", valid_windows},
                      {"gesture_windows", gesture_windows},
                      {"labelled_windows", labelled_windows},
                      {"CA", ca_debounced},
                      {"CA_argmax", ca_raw},
                      {"confusion_matrix", confusion},
                      {"transitions", transitions},
                      {"missed_transitions", missed_transitions},
                      {"transition_delay_mean_s", mean_delay_s},
                      {"transition_delay_median_s", median_delay_s},
                      {"grasp_success", g},
                      {"grasp_onset_s", grasp_onset_s},
                      {"force_estimate", f},
                      {"force_estimate_all", fit_json(force_all)},
                      {"grip_command", c},
                      {"grip_command_all", fit_json(grip_all)},
                      {"grip_command_session", fit_json(grip_session)},
                      {"held_s", held_s},
                      {"grip_changes_per_s", grip_changes_per_s},
                      {"grip_jerk_rms_n_s3", grip_jerk_rms},
                      {"target_jerk_rms_m_s3", target_jerk_rms},
                      {"pose_samples", pose_samples},
                      {"position_rmse_m", position_rmse_m},
                      {"position_drift_m_per_min", position_drift_m_per_min},
                      {"target_rmse_m", target_rmse_m},
                      {"target_drift_m_per_min", target_drift_m_per_min},
                      {"orientation_error_deg", orientation_error_deg},
                      {"orientation_p95_deg", orientation_p95_deg},
                      {"classes", classes}};
  // The names of 0.1, kept for this release.
  j["ca_raw"] = ca_raw;
  j["ca_debounced"] = ca_debounced;
  j["confusion"] = confusion;
  j["force"] = f_alias;
  j["force_all"] = {{"windows", force_all.windows}, {"r2", force_all.r2}, {"rmse_n", force_all.rmse}};
  return j;
}

}  // namespace midhmi::eval
