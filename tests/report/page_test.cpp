// The report page built from a session whose decoding errors are known.
#include <gtest/gtest.h>

#include <regex>

#include "midhmi/core/error.hpp"
#include "midhmi/eval/decode_metrics.hpp"
#include "midhmi/report/colours.hpp"
#include "midhmi/report/emg_energy.hpp"
#include "midhmi/report/html.hpp"
#include "midhmi/report/page.hpp"
#include "report_fixture.hpp"
#include "thrown_message.hpp"

namespace midhmi::report {
namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// The text of the metrics table's cell next to `name`.
std::string metric(const std::string& page, const std::string& name) {
  const std::string key = "<tr><td>" + escape_html(name) + "</td><td>";
  const auto at = page.find(key);
  if (at == std::string::npos) return "(no row '" + name + "')";
  const auto from = at + key.size();
  return page.substr(from, page.find("</td>", from) - from);
}

struct Built {
  eval::DecodeMetrics metrics;
  std::string page;
};

Built build(const io::Recording& r, const DecodedSession& d) {
  ReportOptions o;
  o.recording_name = "s1.h5";
  check_matches(r, d, o);
  Built b;
  b.metrics = eval::decode_metrics(r, d.windows(), d.classes, o.window_length_s);
  b.page = build_report(r, d, b.metrics, o);
  return b;
}

TEST(ReportPage, HoldsEveryPlotOnceAndNoScriptOrNetwork) {
  const Built b = build(test::recording(), test::decoded());
  for (const auto& id : plot_ids()) {
    EXPECT_EQ(count(b.page, "<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"" + id + "\""), 1u) << id;
  }
  EXPECT_EQ(count(b.page, "<svg "), plot_ids().size());
  EXPECT_EQ(count(b.page, "id=\"missing-"), 0u);
  EXPECT_EQ(b.page.find("<script"), std::string::npos);
  // The only URL is the SVG namespace, which is a name, not a fetch.
  EXPECT_EQ(count(b.page, "http"), count(b.page, "http://www.w3.org/2000/svg"));
  EXPECT_EQ(b.page.find("@import"), std::string::npos);
  EXPECT_EQ(b.page.find("<link"), std::string::npos);
  EXPECT_EQ(b.page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(b.page.find("subject S&lt;1&gt;"), std::string::npos);  // escaped, from the file
}

TEST(ReportPage, MetricsTableShowsTheKnownErrors) {
  const auto d = test::decoded(3);
  const Built b = build(test::recording(), d);
  const long n = long(d.size());
  ASSERT_EQ(b.metrics.labelled_windows, n);
  EXPECT_EQ(metric(b.page, "windows (valid / all)"), std::to_string(n) + " / " + std::to_string(n));
  EXPECT_EQ(metric(b.page, "gesture CA, arg-max"), "100.0 %");
  EXPECT_EQ(metric(b.page, "gesture CA, debounced"), format_fixed(100.0 * double(n - 3) / double(n), 1) + " %");
  EXPECT_EQ(metric(b.page, "transitions (missed)"), "2 (0)");
  // The estimate is the sensor + 0.5 N; the command a constant 7 N.
  EXPECT_EQ(metric(b.page, "force estimate R2 / RMSE, all grasps"), format_fixed(b.metrics.force_all.r2, 3) + " / 0.50 N");
  EXPECT_EQ(metric(b.page, "grip command R2 / RMSE, all grasps"),
            format_fixed(b.metrics.grip_all.r2, 3) + " / " + format_fixed(b.metrics.grip_all.rmse, 2) + " N");
  EXPECT_GT(b.metrics.grip_all.rmse, 0.5) << "a constant command is further off than the estimate";
  EXPECT_EQ(metric(b.page, "position RMSE"), "0.00 cm");
  EXPECT_EQ(metric(b.page, "orientation error, mean / p95"), "0.00 / 0.00 deg");
  // Per grasp: CG only, over the windows decoded as CG.
  EXPECT_NE(b.page.find("<tr><td>CG</td><td>" + std::to_string(b.metrics.force.at("CG").windows) + "</td><td>" +
                        format_fixed(b.metrics.force.at("CG").r2, 3) + "</td><td>0.50</td><td>" +
                        format_fixed(b.metrics.grip.at("CG").r2, 3) + "</td><td>" + format_fixed(b.metrics.grip.at("CG").rmse, 2) +
                        "</td></tr>"),
            std::string::npos);
  EXPECT_GT(b.metrics.force.at("CG").r2, 0.9);
  // The confusion matrix: the late windows are CG decoded as rest.
  EXPECT_EQ(b.metrics.confusion[1][0], 3);
  EXPECT_NE(b.page.find("<title>true CG, decoded Re: 3 windows"), std::string::npos);
}

TEST(ReportPage, TimelineShowsTheTrueGraspAndTheDecodedOne) {
  const Built b = build(test::recording(), test::decoded(3));
  const auto from = b.page.find("id=\"plot-gesture-timeline\"");
  const std::string svg = b.page.substr(from, b.page.find("</svg>", from) - from);
  EXPECT_EQ(count(svg, "<title>CG 2.00-4.00 s</title>"), 1u);  // the label
  // The decoded grasp starts 3 windows late: at the window whose centre is the 4th in the grasp.
  EXPECT_EQ(count(svg, "<title>CG "), 2u);
  EXPECT_EQ(count(svg, "<title>Re "), 2u + 2u);  // two rest labels, two decoded rests
}

TEST(ReportPage, EnergyMapShowsEachChannelsRms) {
  const auto r = test::recording();
  // In the grasp channel c alternates at +-(c + 1) µV: its RMS is c + 1.
  const auto rms = channel_rms(*r.emg, 2.5, 3.5);
  ASSERT_EQ(rms.size(), 64u);
  for (int c = 0; c < 64; ++c) EXPECT_NEAR(rms[std::size_t(c)], c + 1, 1e-9) << c;
  const auto rest = channel_rms(*r.emg, 0.5, 1.5);
  EXPECT_NEAR(rest[10], 1.0, 1e-9);
  EXPECT_TRUE(std::isnan(channel_rms(*r.emg, 7, 8)[0]));
  const auto moments = energy_moments(r, 16);
  ASSERT_EQ(moments.size(), 3u);
  EXPECT_EQ(moments[1].label, "CG  3.0 s");
  EXPECT_DOUBLE_EQ(moments[1].t_from, 2.5);
  EXPECT_DOUBLE_EQ(moments[1].t_to, 3.5);
  EXPECT_EQ(energy_moments(r, 2).size(), 2u);
  const Built b = build(r, test::decoded());
  EXPECT_NE(b.page.find("<title>ch 64: 64</title>"), std::string::npos);
  EXPECT_NE(b.page.find("<title>ch 1: 1</title>"), std::string::npos);
  EXPECT_NE(b.page.find("(4 x 16; channel 1 top left"), std::string::npos);
}

TEST(ReportPage, GridShapeFromTheLayout) {
  EXPECT_EQ(grid_shape("4x16", 64).rows, 4);
  EXPECT_EQ(grid_shape("4 x 16", 64).cols, 16);
  EXPECT_EQ(grid_shape("4x16", 8).rows, 1);  // does not account for the channels
  EXPECT_EQ(grid_shape("4x16", 8).cols, 8);
  EXPECT_EQ(grid_shape("", 8).cols, 8);
  EXPECT_EQ(grid_shape("4x1b", 4).rows, 1);
  EXPECT_EQ(grid_shape("x", 3).cols, 3);
}

TEST(ReportPage, SaysWhichStreamIsMissingInsteadOfPlottingIt) {
  const Built b = build(test::recording(/*force*/ false, /*mocap*/ false, /*labels*/ false), test::decoded());
  for (const char* id : {"missing-force", "missing-mocap", "missing-labels", "missing-confusion"})
    EXPECT_EQ(count(b.page, std::string("id=\"") + id + "\""), 1u) << id;
  for (const char* id : {"plot-force", "plot-trajectory-xy", "plot-trajectory-xz", "plot-trajectory-yz", "plot-confusion"})
    EXPECT_EQ(b.page.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
  // Still plotted: the decoded gesture (without labels) and the sEMG.
  EXPECT_NE(b.page.find("id=\"plot-gesture-timeline\""), std::string::npos);
  EXPECT_NE(b.page.find("id=\"plot-emg-energy\""), std::string::npos);
  EXPECT_NE(b.page.find("s1.h5 has no force stream"), std::string::npos);
  EXPECT_EQ(metric(b.page, "gesture CA, debounced"), "n/a (no labels)");
  EXPECT_EQ(metric(b.page, "position RMSE"), "n/a (no motion capture)");
  EXPECT_EQ(metric(b.page, "force estimate R2 / RMSE, all grasps"), "n/a (no force sensor)");
  EXPECT_EQ(metric(b.page, "grip command R2 / RMSE, whole session"), "n/a (no force sensor)");

  io::Recording no_emg = test::recording();
  no_emg.emg.reset();
  EXPECT_NE(build(no_emg, test::decoded()).page.find("id=\"missing-emg\""), std::string::npos);
}

TEST(ReportPage, SaysWhichLabelsAreNotScored) {
  auto r = test::recording();
  r.labels->names[2] = "pinch";  // no label uses index 2, but the name is not a class
  const Built b = build(r, test::decoded());
  EXPECT_NE(b.page.find("id=\"unscored-labels\">Labels with no class in the decoding, not scored: pinch.</p>"),
            std::string::npos);
  EXPECT_EQ(build(test::recording(), test::decoded()).page.find("unscored-labels"), std::string::npos);
}

TEST(ReportPage, RefusesADecodingOfAnotherSession) {
  ReportOptions o;
  o.recording_name = "s1.h5";
  auto r = test::recording();
  r.labels->names = {"rest", "fist", "a", "b", "c", "d", "e", "f"};
  std::string message = midhmi::test::thrown_message(
      [&] { check_matches(r, test::decoded(), o); });
  EXPECT_NE(message.find("decoded.csv and s1.h5 do not match"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("(rest, fist"), std::string::npos) << message;
  auto shorter = test::recording();
  shorter.emg->t.resize(4000);
  shorter.emg->data.conservativeResize(4000, 64);
  message = midhmi::test::thrown_message(
      [&] { check_matches(shorter, test::decoded(), o); });
  EXPECT_NE(message.find("the windows run from 0.075 to"), std::string::npos)
      << message;
}

// The section of the page from `id`'s element to the next section.
std::string section(const std::string& page, const std::string& id) {
  const auto at = page.find("<section id=\"" + id + "\"");
  if (at == std::string::npos) return {};
  return page.substr(at, page.find("</section>", at) - at);
}

TEST(ReportPage, TrajectoryPlotsDrawEveryComparedDecoding) {
  const auto r = test::recording();
  const auto d = test::decoded();
  ReportOptions o;
  o.recording_name = "s1.h5";
  o.decoded_name = "soft-zupt";
  const auto m = eval::decode_metrics(r, d.windows(), d.classes, o.window_length_s);
  const std::string alone = section(build_report(r, d, m, o), "trajectory");
  DecodedSession other = d;
  other.hand_position *= 2.0;  // another path of the same session
  const std::string both = section(build_report(r, d, m, o, {{"ekf", other}}), "trajectory");
  // One more line in each of the three views, in its own colour, named in the legend.
  const std::string compared_line = "stroke=\"" + series_colour(4) + "\"";
  EXPECT_EQ(count(alone, compared_line), 0u);
  EXPECT_EQ(count(both, compared_line), count(both, "stroke=\"" + series_colour(3) + "\""));  // as many pieces as the main path
  EXPECT_GE(count(both, compared_line), 3u);
  EXPECT_EQ(count(both, "<path d="), count(alone, "<path d=") + count(both, compared_line));
  EXPECT_NE(both.find("&#9473;</span> soft-zupt"), std::string::npos);
  EXPECT_NE(both.find("&#9473;</span> ekf"), std::string::npos);
  // A compared decoding of another session is refused like the main one.
  DecodedSession later = d;
  for (auto& t : later.t) t += 1000;
  EXPECT_THROW(build_report(r, d, m, o, {{"ekf", later}}), InputError);
}

TEST(ReportDecodedCsv, NamesAMissingColumnAndTheFile) {
  std::string message = midhmi::test::thrown_message([&] {
    decoded_from_table(io::CsvTable::parse(test::decoded_csv(3, "grip_force"),
                                           "run7/decoded.csv"));
  });
  EXPECT_NE(message.find("run7/decoded.csv: no column 'grip_force'"),
            std::string::npos)
      << message;
  EXPECT_THROW(decoded_from_table(io::CsvTable::parse("t,window,valid\n0.1,0,1\n", "x.csv")), InputError);
  // A class index beyond the p_<class> columns, with its line.
  std::string text = test::decoded_csv();
  const auto line2 = text.find('\n') + 1;
  // Replace the gesture field (6th) of the first row with 9.
  std::size_t at = line2;
  for (int i = 0; i < 5; ++i) at = text.find(',', at) + 1;
  text.replace(at, text.find(',', at) - at, "9");
  message = midhmi::test::thrown_message(
      [&] { decoded_from_table(io::CsvTable::parse(text, "d.csv")); });
  EXPECT_NE(
      message.find(
          "d.csv:2: column 'gesture': 9 is not a class index (the table has 8"),
      std::string::npos)
      << message;
  const auto d = test::decoded();
  EXPECT_EQ(d.classes.size(), 8u);
  EXPECT_EQ(d.classes[1], "CG");
  EXPECT_DOUBLE_EQ(d.t.front(), 0.075);
  EXPECT_DOUBLE_EQ(d.hand_position(0, 0), 1.0 + 0.1 * 0.075);
}

TEST(ReportPage, StaysSmallForALongSession) {
  // 5 minutes of windows against a 5-minute recording with dense streams.
  io::Recording r = test::recording();
  const double minutes = 5;
  const int nf = int(minutes * 60 * 100);
  io::MocapStream m;
  m.position.resize(nf, 3);
  m.quat.resize(nf, 4);
  io::ForceStream f;
  for (int k = 0; k < nf; ++k) {
    const double t = k / 100.0;
    m.t.push_back(t);
    m.position.row(k) << 0.1 * std::sin(t), 0.1 * std::cos(0.7 * t), 0.01 * t;
    m.quat.row(k) << 1, 0, 0, 0;
    f.t.push_back(t);
    f.value.push_back(10 + 5 * std::sin(t));
  }
  r.mocap = m;
  r.force = f;
  r.emg->t.back() = minutes * 60;  // the windows below lie within the sEMG
  std::ostringstream csv;
  {
    std::vector<std::string> header = {"t", "window", "valid", "predicted", "gesture", "p_Re", "p_CG", "p_SG", "p_LG",
                                       "p_HG", "p_PP", "p_TP", "p_LP", "force_estimate", "grip_force", "pose_valid",
                                       "hand_px", "hand_py", "hand_pz", "hand_qw", "hand_qx", "hand_qy", "hand_qz"};
    io::CsvWriter w(csv, header);
    for (long k = 0; 0.075 + double(k) * 0.0375 < minutes * 60; ++k) {
      const double t = 0.075 + double(k) * 0.0375;
      const int g = (k / 7) % 3;  // a flickering decoder: many bands
      w.row(std::vector<double>{t, double(k), 1, double(g), double(g), 0.5, 0.5, 0, 0, 0, 0, 0, 0, 9 + std::sin(t), 9, 1,
                                0.1 * std::sin(t) + 0.01, 0.1 * std::cos(0.7 * t), 0.01 * t, 1, 0, 0, 0});
    }
  }
  const auto d = decoded_from_table(io::CsvTable::parse(csv.str(), "long.csv"));
  ASSERT_GT(d.size(), 7900u);
  const Built b = build(r, d);
  EXPECT_LT(b.page.size(), 2u * 1024 * 1024) << b.page.size();
  EXPECT_LT(b.page.size(), 1024u * 1024) << b.page.size();
}

}  // namespace
}  // namespace midhmi::report
