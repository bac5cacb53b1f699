// midhmi report end to end: files in, DIR/index.html out, and the errors
// a user meets (a table that is not a decode, a decode of another session).
#include <gtest/gtest.h>

#include "midhmi/io/recording_file.hpp"
#include "midhmi/report/page.hpp"
#include "midhmi_test.hpp"
#include "report_fixture.hpp"

namespace midhmi::report {
namespace {

class ReportCli : public ::testing::Test {
 protected:
  void SetUp() override {
    io::write_recording(dir_ / "s1.h5", test::recording());
    midhmi::test::write_file(dir_ / "decoded.csv", test::decoded_csv());
  }
  std::string args(const std::string& decoded, const std::string& out) const {
    return "report --decoded " + (dir_ / decoded).string() + " --recording " + (dir_ / "s1.h5").string() + " --out " +
           (dir_ / out).string();
  }
  midhmi::test::TempDir dir_{"report-cli"};
};

TEST_F(ReportCli, WritesTheIndexPage) {
  const auto r = midhmi::test::run_cli(args("decoded.csv", "out/nested"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string page = midhmi::test::read_file(dir_ / "out/nested/index.html");
  for (const auto& id : plot_ids()) EXPECT_NE(page.find("id=\"" + id + "\""), std::string::npos) << id;
  EXPECT_NE(page.find("Recording <b>s1.h5</b>"), std::string::npos);
  EXPECT_NE(r.err.find("index.html"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "out/nested/index.html.partial"));
}

TEST_F(ReportCli, WindowLengthComesFromTheModel) {
  const std::string model = (midhmi::test::fixtures_dir() / "model_small.safetensors").string();
  const auto r = midhmi::test::run_cli(args("decoded.csv", "out") + " --model " + model);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // model_small's window: 15 samples at 2 kHz.
  EXPECT_NE(midhmi::test::read_file(dir_ / "out/index.html").find("(window 7.5 ms)"), std::string::npos);
}

TEST_F(ReportCli, NamesTheMissingColumnAndTheFile) {
  midhmi::test::write_file(dir_ / "bad.csv", test::decoded_csv(3, "hand_pz"));
  const auto r = midhmi::test::run_cli(args("bad.csv", "out"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.csv: no column 'hand_pz'"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "out/index.html"));
}

TEST_F(ReportCli, RefusesClassesThatMatchNeitherTheLabelsNorTheModel) {
  std::string text = test::decoded_csv();
  for (const char* c : {"Re", "CG", "SG", "LG", "HG", "PP", "TP", "LP"}) {
    const std::string from = std::string("p_") + c + ",", to = std::string("p_x") + c + ",";
    text.replace(text.find(from), from.size(), to);
  }
  midhmi::test::write_file(dir_ / "other.csv", text);
  auto r = midhmi::test::run_cli(args("other.csv", "out"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("other.csv and s1.h5 do not match: the decoding's classes (xRe, xCG"), std::string::npos) << r.err;
  const std::string model = (midhmi::test::fixtures_dir() / "model_small.safetensors").string();
  r = midhmi::test::run_cli(args("other.csv", "out") + " --model " + model);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("other.csv was not decoded by"), std::string::npos) << r.err;
}

TEST_F(ReportCli, BadArgumentsAreUsageErrors) {
  auto r = midhmi::test::run_cli(args("decoded.csv", "out") + " --window 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--window"), std::string::npos) << r.err;
  r = midhmi::test::run_cli(args("nothere.csv", "out"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nothere.csv"), std::string::npos) << r.err;
  r = midhmi::test::run_cli("report --decoded x.csv");
  EXPECT_EQ(r.exit_code, 2);
  r = midhmi::test::run_cli("report --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("plot-emg-energy"), std::string::npos);
}

}  // namespace
}  // namespace midhmi::report
