// midhmi demo with the shipped default models, on short sessions of a new
// simulated subject: the table is printed with sensible numbers (the
// default models decode a subject they never saw), the report is written.
#include <gtest/gtest.h>

#include <regex>

#include "midhmi_test.hpp"

namespace midhmi {
namespace {

// The first percentage after `label` in the demo's table.
double first_percent_after(const std::string& text, const std::string& label) {
  const auto at = text.find(label);
  if (at == std::string::npos) return -1;
  std::smatch m;
  const std::string rest = text.substr(at);
  if (!std::regex_search(rest, m, std::regex("\\| ([0-9.]+) %"))) return -1;
  return std::stod(m[1]) / 100;
}

TEST(DemoCli, DecodesANewSubjectWithEachDefaultModel) {
  for (const char* profile : {"midhmi", "myo"}) {
    SCOPED_TRACE(profile);
    test::TempDir dir(std::string("demo-") + profile);
    const auto r = test::run_cli(std::string("demo --profile ") + profile + " --grasp-s 3 --repetitions 1 --out " +
                                 (dir / "report").string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("## Gestures"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("## Grasps: online success"), std::string::npos);
    EXPECT_NE(r.out.find("## Hand pose against motion capture"), std::string::npos);
    EXPECT_NE(r.out.find("## Decoding cost"), std::string::npos);
    // Eight classes, chance 1/8: the default models do far better on a new subject
    // (docs/models.md: about 92 % for the 64-channel one, 50-60 % for the MYO one).
    const double ca = first_percent_after(r.out, "| CA, arg-max");
    EXPECT_GT(ca, std::string(profile) == "myo" ? 0.35 : 0.8) << r.out;
    const std::string page = test::read_file(dir / "report" / "index.html");
    for (const char* id : {"plot-gesture-timeline", "plot-force", "plot-trajectory-xy", "plot-emg-energy", "plot-confusion"})
      EXPECT_NE(page.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
  }
}

TEST(DemoCli, BadOptionsAreNamed) {
  const auto r = test::run_cli("demo --grasp-s 1 --out /tmp/never");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--grasp-s must be at least 2 s"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace midhmi
