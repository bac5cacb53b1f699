// The report in a real browser: headless Chromium loads the page and every
// plot is there and drawn. Skipped where no Chromium is installed (Debian:
// apt-get install chromium).
#include <gtest/gtest.h>

#include <cstdlib>
#include <regex>

#include "midhmi/eval/decode_metrics.hpp"
#include "midhmi/report/page.hpp"
#include "headless_browser.hpp"
#include "midhmi_test.hpp"
#include "report_fixture.hpp"

namespace midhmi::report {
namespace {

// The DOM after the browser has loaded and laid out the page.
std::string dump_dom(const std::string& chromium, const std::filesystem::path& page, const std::filesystem::path& dir) {
  const auto out = dir / "dom.html", err = dir / "chromium.err";
  // A profile of its own, so that a running browser of the user is not reused.
  const std::string cmd = "timeout 120 '" + chromium + "' --headless --disable-gpu --no-sandbox --no-first-run " +
                          "--user-data-dir='" + (dir / "profile").string() + "' --dump-dom 'file://" +
                          page.string() + "' >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(status, 0) << cmd << "\n" << midhmi::test::read_file(err);
  return midhmi::test::read_file(out);
}

std::string page_for(const io::Recording& r, const DecodedSession& d) {
  ReportOptions o;
  o.recording_name = "s1.h5";
  const auto m = eval::decode_metrics(r, d.windows(), d.classes, o.window_length_s);
  return build_report(r, d, m, o);
}

class ReportBrowser : public ::testing::Test {
 protected:
  void SetUp() override {
    chromium_ = midhmi::test::find_chromium();
    if (chromium_.empty())
      GTEST_SKIP() << "no chromium or chromium-browser on the PATH (Debian: apt-get install chromium; or set "
                      "MIDHMI_CHROMIUM): the report was not checked in a browser";
  }
  std::string chromium_;
  midhmi::test::TempDir dir_{"report-browser"};
};

TEST_F(ReportBrowser, EveryPlotIsInTheRenderedPage) {
  const std::string page = page_for(test::recording(), test::decoded());
  midhmi::test::write_file(dir_ / "index.html", page);
  const std::string dom = dump_dom(chromium_, dir_ / "index.html", dir_.path());
  ASSERT_FALSE(dom.empty());
  for (const auto& id : plot_ids()) {
    // The browser parsed it into an svg element with drawn children.
    const std::regex svg("<svg[^>]*\\bid=\"" + id + "\"[^>]*>([\\s\\S]*?)</svg>");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(dom, m, svg)) << id << " is not in the rendered DOM";
    const std::string body = m[1];
    EXPECT_TRUE(body.find("<path") != std::string::npos || body.find("<rect") != std::string::npos)
        << id << " has no path or rect";
  }
}

// Layout, not only parsing: a copy of the page with a probe script that
// writes each plot's rendered size, and the number of its shapes that the
// browser gave a non-empty box, into the DOM that --dump-dom prints. (The
// report itself has no script.)
TEST_F(ReportBrowser, EveryPlotIsLaidOutWithVisibleShapes) {
  std::string page = page_for(test::recording(), test::decoded());
  ASSERT_EQ(page.find("<script"), std::string::npos);
  const std::string probe =
      "<script>for(const s of document.querySelectorAll('svg[id^=\"plot-\"]')){"
      "const r=s.getBoundingClientRect();let n=0;"
      "for(const e of s.querySelectorAll('path,rect,line,circle')){const b=e.getBBox();if(b.width>0||b.height>0)n++;}"
      "const p=document.createElement('p');p.className='probe';p.textContent=s.id+' '+Math.round(r.width)+' '+"
      "Math.round(r.height)+' '+n;document.body.appendChild(p);}</script>";
  page.insert(page.rfind("</body>"), probe);
  midhmi::test::write_file(dir_ / "probe.html", page);
  const std::string dom = dump_dom(chromium_, dir_ / "probe.html", dir_.path());
  for (const auto& id : plot_ids()) {
    const std::regex line("<p class=\"probe\">" + id + " ([0-9]+) ([0-9]+) ([0-9]+)</p>");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(dom, m, line)) << id << ": no probe output (did the page load?)";
    EXPECT_GT(std::stoi(m[1]), 100) << id << " width";
    EXPECT_GT(std::stoi(m[2]), 100) << id << " height";
    EXPECT_GT(std::stoi(m[3]), 5) << id << " visible shapes";
  }
}

TEST_F(ReportBrowser, MissingStreamsAreSaidInTheRenderedPage) {
  const std::string page = page_for(test::recording(false, false, true), test::decoded());
  midhmi::test::write_file(dir_ / "index.html", page);
  const std::string dom = dump_dom(chromium_, dir_ / "index.html", dir_.path());
  EXPECT_NE(dom.find("id=\"missing-force\""), std::string::npos);
  EXPECT_NE(dom.find("id=\"missing-mocap\""), std::string::npos);
  EXPECT_EQ(dom.find("id=\"plot-force\""), std::string::npos);
  EXPECT_NE(dom.find("id=\"plot-confusion\""), std::string::npos);
}

}  // namespace
}  // namespace midhmi::report
