#include "midhmi/report/page.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "midhmi/core/error.hpp"
#include "midhmi/core/version.hpp"
#include "midhmi/report/colours.hpp"
#include "midhmi/report/downsample.hpp"
#include "midhmi/report/emg_energy.hpp"
#include "midhmi/report/heat_map.hpp"
#include "midhmi/report/html.hpp"
#include "midhmi/report/line_plot.hpp"
#include "midhmi/report/matrix_plot.hpp"
#include "midhmi/report/timeline.hpp"

namespace midhmi::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const char* kStyle =
    "body{font-family:sans-serif;margin:24px auto;max-width:960px;color:#222;line-height:1.4}"
    "h1{font-size:22px;margin-bottom:4px}h2{font-size:17px;margin:28px 0 6px;border-bottom:1px solid #ddd}"
    "table{border-collapse:collapse;font-size:13px;margin:6px 0}"
    "td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}th{background:#f3f3f3}"
    "td:first-child,th:first-child{text-align:left}"
    ".source{font-size:13px;color:#555}.missing{color:#a33;font-style:italic}"
    ".views{display:flex;flex-wrap:wrap;gap:8px}.note{font-size:12px;color:#555}"
    "svg{display:block;max-width:100%;height:auto}.views svg{display:inline-block}";

std::string missing(const std::string& id, const std::string& text) {
  return "<p class=\"missing\" id=\"" + escape_html(id) + "\">" + escape_html(text) + "</p>";
}

std::string percent(double share) { return format_fixed(100 * share, 1) + " %"; }

// Linear interpolation; NaN outside the samples.
double interpolate(const std::vector<double>& t, const io::Rows<double>& v, Eigen::Index col, double at) {
  if (t.empty() || at < t.front() || at > t.back()) return kNaN;
  const auto it = std::upper_bound(t.begin(), t.end(), at);
  const std::size_t j = std::min<std::size_t>(std::size_t(it - t.begin()), t.size() - 1), i = j ? j - 1 : 0;
  const double a = t[j] > t[i] ? (at - t[i]) / (t[j] - t[i]) : 0.0;
  return (1 - a) * v(Eigen::Index(i), col) + a * v(Eigen::Index(j), col);
}

// The recording's label index -> the decoding's class index, by name (-1: no such class).
std::vector<int> label_to_class(const io::Recording& r, const DecodedSession& d) {
  std::vector<int> map;
  if (!r.labels) return map;
  for (const auto& name : r.labels->names) {
    const auto it = std::find(d.classes.begin(), d.classes.end(), name);
    map.push_back(it == d.classes.end() ? -1 : int(it - d.classes.begin()));
  }
  return map;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

Interval session_span(const io::Recording& r, const DecodedSession& d) {
  Interval s{d.t.front(), d.t.back()};
  if (r.emg && r.emg->size()) s = merge(s, {r.emg->t.front(), r.emg->t.back()});
  return s;
}

std::string metrics_section(const io::Recording& r, const DecodedSession& d, const eval::DecodeMetrics& m,
                            const ReportOptions& o) {
  std::string h = "<section id=\"metrics\"><h2>Metrics</h2><table id=\"metrics-table\"><tr><th>measure</th><th>value</th></tr>";
  auto row = [&](const std::string& name, const std::string& value) {
    h += "<tr><td>" + escape_html(name) + "</td><td>" + escape_html(value) + "</td></tr>";
  };
  row("windows (valid / all)", std::to_string(m.valid_windows) + " / " + std::to_string(m.windows));
  const bool labelled = r.labels && m.labelled_windows > 0;
  row("labelled valid windows", std::to_string(m.labelled_windows));
  row("gesture CA, arg-max", labelled ? percent(m.ca_raw) : "n/a (no labels)");
  row("gesture CA, debounced", labelled ? percent(m.ca_debounced) : "n/a (no labels)");
  if (labelled) {
    row("transitions (missed)", std::to_string(m.transitions) + " (" + std::to_string(m.missed_transitions) + ")");
    row("transition delay, mean / median", format_fixed(1000 * m.mean_delay_s, 0) + " / " +
                                               format_fixed(1000 * m.median_delay_s, 0) + " ms");
  }
  const bool force = r.force && m.force_all.windows > 0;
  const std::string no_force = r.force ? "n/a (no grasp window decoded right)" : "n/a (no force sensor)";
  row("force estimate R2 / RMSE, all grasps", force ? format_fixed(m.force_all.r2, 3) + " / " + format_fixed(m.force_all.rmse, 2) + " N" : no_force);
  row("grip command R2 / RMSE, all grasps", force ? format_fixed(m.grip_all.r2, 3) + " / " + format_fixed(m.grip_all.rmse, 2) + " N" : no_force);
  row("grip command R2 / RMSE, whole session", r.force && m.grip_session.windows > 0
                                                   ? format_fixed(m.grip_session.r2, 3) + " / " + format_fixed(m.grip_session.rmse, 2) + " N"
                                                   : "n/a (no force sensor)");
  if (m.held_s > 0)
    row("while a grasp is held: grip changes / s, grip jerk RMS", format_fixed(m.grip_changes_per_s, 2) + " / " +
                                                                    format_fixed(m.grip_jerk_rms, 1) + " N/s^3");
  const bool pose = r.mocap && m.pose_samples > 0;
  const std::string no_pose = r.mocap ? "n/a (no valid decoded pose)" : "n/a (no motion capture)";
  row("position RMSE", pose ? format_fixed(100 * m.position_rmse_m, 2) + " cm" : no_pose);
  row("position drift", pose ? format_fixed(100 * m.position_drift_m_per_min, 2) + " cm/min" : no_pose);
  row("position target RMSE / drift", pose ? format_fixed(100 * m.target_rmse_m, 2) + " cm / " +
                                                 format_fixed(100 * m.target_drift_m_per_min, 2) + " cm/min"
                                           : no_pose);
  row("orientation error, mean / p95", pose ? format_fixed(m.orientation_error_deg, 2) + " / " +
                                                  format_fixed(m.orientation_p95_deg, 2) + " deg"
                                            : no_pose);
  h += "</table>";
  if (!m.force.empty()) {
    h += "<table id=\"force-table\"><tr><th>grasp</th><th>windows</th><th>estimate R2</th><th>estimate RMSE (N)</th>"
         "<th>command R2</th><th>command RMSE (N)</th></tr>";
    for (const auto& [name, f] : m.force) {
      const auto g = m.grip.find(name);
      h += "<tr><td>" + escape_html(name) + "</td><td>" + std::to_string(f.windows) + "</td><td>" + format_fixed(f.r2, 3) + "</td><td>" +
           format_fixed(f.rmse, 2) + "</td><td>" + (g != m.grip.end() ? format_fixed(g->second.r2, 3) : "n/a") + "</td><td>" +
           (g != m.grip.end() ? format_fixed(g->second.rmse, 2) : "n/a") + "</td></tr>";
    }
    h += "</table>";
  }
  if (r.labels) {
    // Scored by name: a label the decoding has no class for counts nowhere, which the reader must know.
    std::vector<std::string> unscored;
    const auto map = label_to_class(r, d);
    for (std::size_t i = 0; i < map.size(); ++i)
      if (map[i] < 0) unscored.push_back(r.labels->names[i]);
    if (!unscored.empty())
      h += "<p class=\"missing\" id=\"unscored-labels\">Labels with no class in the decoding, not scored: " +
           escape_html(join(unscored)) + ".</p>";
  }
  h += "<p class=\"note\">Each window is scored against the label at its centre (window " +
       format_fixed(1000 * o.window_length_s, 1) +
       " ms); force over the windows of a grasp where the decoded gesture is that grasp; pose as displacement from "
       "the first valid output against motion capture's. Classes: " +
       escape_html(join(d.classes)) + ".</p></section>";
  return h;
}

std::string timeline_section(const io::Recording& r, const DecodedSession& d, const ReportOptions& o) {
  std::string h = "<section id=\"gesture-timeline\"><h2>Gesture: true and decoded</h2>";
  const Interval span = session_span(r, d);
  std::vector<TimelineRow> rows;
  if (r.labels) {
    const auto map = label_to_class(r, d);
    TimelineRow truth{"true label", {}};
    for (std::size_t i = 0; i < r.labels->size(); ++i)
      truth.bands.push_back({r.labels->t_start[i], r.labels->t_end[i], map[std::size_t(r.labels->gesture[i])]});
    rows.push_back(std::move(truth));
  }
  // The decoded gesture holds from a window's end to the next one's.
  rows.push_back({"decoded (debounced)", bands_from_steps(d.t, d.gesture, span.hi)});
  std::vector<int> invalid(d.size());
  bool any_invalid = false;
  for (std::size_t i = 0; i < d.size(); ++i) {
    invalid[i] = d.valid[i] ? -1 : int(d.classes.size());
    any_invalid = any_invalid || !d.valid[i];
  }
  std::vector<std::string> categories = d.classes;
  TimelineOptions to;
  if (any_invalid) {
    rows.push_back({"invalid window", bands_from_steps(d.t, invalid, span.hi)});
    categories.push_back("invalid");
    for (std::size_t k = 0; k < d.classes.size(); ++k) to.colours.push_back(class_colour(int(k)));
    to.colours.push_back("#444444");
  }
  h += timeline("plot-gesture-timeline", "Gesture over time", rows, categories, span, to);
  if (!r.labels)
    h += missing("missing-labels", o.recording_name + " has no labels: only the decoded gesture is shown.");
  return h + "</section>";
}

std::string force_section(const io::Recording& r, const DecodedSession& d, const ReportOptions& o) {
  std::string h = "<section id=\"force\"><h2>Grasp force: true and decoded</h2>";
  if (!r.force || r.force->size() == 0)
    return h + missing("missing-force", o.recording_name + " has no force stream: there is no reference to plot the decoded force against.") + "</section>";
  std::vector<Series> s;
  auto add = [&](std::string name, const std::vector<double>& x, const std::vector<double>& y, std::string colour) {
    XY xy = downsample_min_max(x, y, o.max_points);
    Series se;
    se.name = std::move(name);
    se.x = std::move(xy.x);
    se.y = std::move(xy.y);
    se.colour = std::move(colour);
    s.push_back(std::move(se));
  };
  add("force sensor", r.force->t, r.force->value, "#222222");
  add("grip command", d.t, d.grip_force, series_colour(3));
  s.back().step = true;
  s.back().width = 1.8;
  add("MCF-Net estimate", d.t, d.force_estimate, series_colour(0));
  s.back().width = 1;
  s.back().dashed = true;
  LinePlotOptions lo;
  lo.x_label = "time (s)";
  lo.y_label = "force (N)";
  lo.x_domain = session_span(r, d);
  h += line_plot("plot-force", "Grasp force", s, lo);
  return h + "</section>";
}

// A decoding's valid hand positions in cm, as displacements from its
// first valid pose, strided to at most `max_points`; a gap in the valid
// outputs breaks the line (NaN) rather than bridging it.
std::array<std::vector<double>, 3> decoded_path(const DecodedSession& d, std::size_t max_points) {
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < d.size(); ++i)
    if (d.pose_valid[i]) rows.push_back(i);
  std::array<std::vector<double>, 3> e;
  if (rows.empty()) return e;
  const Eigen::Vector3d p0 = d.hand_position.row(Eigen::Index(rows.front())).transpose();
  for (std::size_t k : stride_indices(rows.size(), max_points)) {
    const std::size_t i = rows[k];
    if (k > 0 && rows[k - 1] + 1 != i && !e[0].empty())
      for (auto& v : e) v.push_back(kNaN);
    for (int a = 0; a < 3; ++a) e[std::size_t(a)].push_back(100 * (d.hand_position(Eigen::Index(i), a) - p0[a]));
  }
  return e;
}

std::string trajectory_section(const io::Recording& r, const DecodedSession& d, const ReportOptions& o,
                               const std::vector<ComparedDecoding>& compared) {
  std::string h = "<section id=\"trajectory\"><h2>Hand trajectory against motion capture</h2>";
  if (!r.mocap || r.mocap->size() == 0)
    return h + missing("missing-mocap", o.recording_name + " has no motion capture: there is no reference trajectory.") + "</section>";
  // Every path as displacements from its first valid decoded pose, with
  // motion capture's taken at the main decoding's first: the decoder's world
  // origin is its own, so only displacements compare (as in the metrics).
  std::optional<std::size_t> first;
  for (std::size_t i = 0; i < d.size() && !first; ++i)
    if (d.pose_valid[i]) first = i;
  const auto& mc = *r.mocap;
  double t0 = mc.t.front(), t1 = mc.t.back();
  Eigen::Vector3d mocap0(mc.position(0, 0), mc.position(0, 1), mc.position(0, 2));
  if (first) {
    t0 = std::max(d.t[*first], mc.t.front());
    t1 = std::min(d.t.back(), mc.t.back());
    for (int a = 0; a < 3; ++a)
      if (const double v = interpolate(mc.t, mc.position, a, d.t[*first]); std::isfinite(v)) mocap0[a] = v;
  }
  std::vector<std::size_t> mocap_rows;
  for (std::size_t i = 0; i < mc.size(); ++i)
    if (mc.t[i] >= t0 && mc.t[i] <= t1) mocap_rows.push_back(i);
  std::array<std::vector<double>, 3> m;
  for (std::size_t k : stride_indices(mocap_rows.size(), o.max_path_points))
    for (int a = 0; a < 3; ++a) m[std::size_t(a)].push_back(100 * (mc.position(Eigen::Index(mocap_rows[k]), a) - mocap0[a]));
  struct Path {
    std::string name, colour;
    std::array<std::vector<double>, 3> xyz;
  };
  std::vector<Path> paths = {{o.decoded_name, series_colour(3), decoded_path(d, o.max_path_points)}};
  for (std::size_t k = 0; k < compared.size(); ++k)
    paths.push_back({compared[k].name, series_colour(int(4 + k)), decoded_path(compared[k].decoded, o.max_path_points)});

  h += "<p class=\"note\"><span style=\"color:#222\">&#9473;</span> motion capture";
  for (const auto& p : paths)
    h += " &nbsp; <span style=\"color:" + p.colour + "\">&#9473;</span> " + escape_html(p.name);
  h += "; a dot marks the start. Centimetres, the same scale on both axes.</p>";
  h += "<div class=\"views\">";
  const char* names[3] = {"x", "y", "z"};
  const int views[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  for (const auto& v : views) {
    const std::string id = std::string("plot-trajectory-") + names[v[0]] + names[v[1]];
    std::vector<Series> s(1);
    s[0].name = "motion capture";
    s[0].x = m[std::size_t(v[0])];
    s[0].y = m[std::size_t(v[1])];
    s[0].colour = "#222222";
    s[0].mark_start = true;
    for (const auto& p : paths) {
      Series e;
      e.name = p.name;
      e.x = p.xyz[std::size_t(v[0])];
      e.y = p.xyz[std::size_t(v[1])];
      e.colour = p.colour;
      e.width = 1.2;
      s.push_back(std::move(e));
    }
    LinePlotOptions lo;
    lo.width = 310;
    lo.height = 300;
    lo.margins.left = 48;
    lo.margins.right = 10;
    lo.legend = false;
    lo.equal_aspect = true;
    lo.x_label = std::string(names[v[0]]) + " (cm)";
    lo.y_label = std::string(names[v[1]]) + " (cm)";
    h += line_plot(id, std::string(names[v[0]]) + "-" + names[v[1]] + " view", s, lo);
  }
  h += "</div>";
  if (!first) h += "<p class=\"missing\">The decoding has no valid pose: only motion capture is shown.</p>";
  return h + "</section>";
}

std::string energy_section(const io::Recording& r, const ReportOptions& o) {
  std::string h = "<section id=\"emg-energy\"><h2>sEMG energy map</h2>";
  if (!r.emg || r.emg->size() == 0)
    return h + missing("missing-emg", o.recording_name + " has no sEMG stream.") + "</section>";
  const auto& emg = *r.emg;
  const GridShape g = grid_shape(emg.layout, emg.channels());
  std::vector<HeatPanel> panels;
  for (const auto& moment : energy_moments(r, o.energy_panels))
    panels.push_back({moment.label, channel_rms(emg, moment.t_from, moment.t_to)});
  HeatMapOptions ho;
  ho.rows = g.rows;
  ho.cols = g.cols;
  ho.cell = std::clamp(144.0 / g.cols, 9.0, 24.0);
  ho.unit = "\xC2\xB5V RMS";
  ho.panels_per_row = std::max(1, int(880 / (g.cols * ho.cell + 18)));
  h += "<p class=\"note\">RMS of each channel (its mean removed) over the middle second of each labelled interval, "
       "laid out as the electrode array (" +
       std::to_string(g.rows) + " x " + std::to_string(g.cols) +
       (emg.layout.empty() || g.rows == 1 ? std::string(", no layout in the recording: one row") : std::string()) +
       "; channel 1 top left, along the rows); one colour scale for every panel.</p>";
  h += heat_map("plot-emg-energy", "sEMG energy per channel", panels, ho);
  return h + "</section>";
}

std::string confusion_section(const io::Recording& r, const eval::DecodeMetrics& m, const ReportOptions& o) {
  std::string h = "<section id=\"confusion\"><h2>Confusion matrix (debounced gesture)</h2>";
  if (!r.labels || m.labelled_windows == 0)
    return h + missing("missing-confusion", r.labels ? "No valid window falls within a label: nothing to count." : o.recording_name + " has no labels: nothing to count against.") + "</section>";
  h += confusion_plot("plot-confusion", "Confusion matrix", m.classes, m.confusion);
  return h + "</section>";
}

}  // namespace

const std::vector<std::string>& plot_ids() {
  static const std::vector<std::string> ids = {"plot-gesture-timeline", "plot-force",        "plot-trajectory-xy",
                                               "plot-trajectory-xz",    "plot-trajectory-yz", "plot-emg-energy",
                                               "plot-confusion"};
  return ids;
}

void check_matches(const io::Recording& r, const DecodedSession& d, const ReportOptions& o) {
  if (r.labels) {
    const auto map = label_to_class(r, d);
    if (std::none_of(map.begin(), map.end(), [](int k) { return k >= 0; }))
      throw InputError(d.source + " and " + o.recording_name + " do not match: the decoding's classes (" +
                       join(d.classes) + ") share no name with the recording's labels (" + join(r.labels->names) +
                       ")");
  }
  if (r.emg && r.emg->size() > 0 && d.size() > 0) {
    // A window ends on an sEMG sample, so its time lies within the sEMG;
    // one that does not comes from another session.
    const double slack = 1.0 / std::max(r.emg->rate_hz, 1.0);
    if (d.t.front() < r.emg->t.front() - slack || d.t.back() > r.emg->t.back() + slack)
      throw InputError(d.source + " and " + o.recording_name + " do not match: the windows run from " +
                       format_fixed(d.t.front(), 3) + " to " + format_fixed(d.t.back(), 3) + " s, the recording's sEMG from " +
                       format_fixed(r.emg->t.front(), 3) + " to " + format_fixed(r.emg->t.back(), 3) + " s");
  }
}

std::string build_report(const io::Recording& r, const DecodedSession& d, const eval::DecodeMetrics& m,
                         const ReportOptions& o, const std::vector<ComparedDecoding>& compared) {
  if (d.size() == 0) throw InputError(d.source + ": no rows (the decode produced no window)");
  for (const auto& c : compared) check_matches(r, c.decoded, o);
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + escape_html(o.title) +
                  "</title><style>" + kStyle + "</style></head><body>";
  h += "<h1>" + escape_html(o.title) + "</h1>";
  std::string who;
  auto describe = [&who](const char* what, const std::string& value) {
    if (!value.empty()) who += std::string(who.empty() ? "" : ", ") + what + " " + value;
  };
  describe("subject", r.subject);
  describe("session", r.session);
  describe("device", r.device);
  const Interval span = session_span(r, d);
  h += "<p class=\"source\">Recording <b>" + escape_html(o.recording_name) + "</b>" +
       (who.empty() ? std::string() : " (" + escape_html(who) + ")") + ", " + format_fixed(span.span(), 1) +
       " s; decoding <b>" + escape_html(d.source) + "</b>, " + std::to_string(d.size()) + " windows.</p>";
  h += metrics_section(r, d, m, o);
  h += timeline_section(r, d, o);
  h += force_section(r, d, o);
  h += trajectory_section(r, d, o, compared);
  h += energy_section(r, o);
  h += confusion_section(r, m, o);
  h += "<footer class=\"note\"><p>Written by midhmi report " + escape_html(library_version()) + ".</p></footer></body></html>\n";
  return h;
}

}  // namespace midhmi::report
