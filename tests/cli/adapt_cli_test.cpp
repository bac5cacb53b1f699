// midhmi adapt end to end: the shipped MYO default adapted without labels
// on a simulated MYO session of a new person; the file changes only in
// ADF-Net's BatchNorm statistics, decodes with `midhmi decode`, and a
// recording the model cannot read is refused by name without a file.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "midhmi/io/safetensors.hpp"
#include "midhmi_test.hpp"

namespace midhmi {
namespace {

TEST(AdaptCli, AdaptsTheStatisticsAndTheFileDecodes) {
  test::TempDir dir("adapt-cli");
  const std::string data = (dir.path() / "sessions").string();
  auto r = test::run_cli("simulate --out " + data + " --profile myo --subjects 1 --first-subject 30 --sessions 2 --grasp-s 3 "
                         "--rest-s 1.5 --seed 31 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string shipped = (test::source_dir() / "models" / "default-myo.safetensors").string();
  const auto adapted = dir.path() / "me.safetensors";
  r = test::run_cli("adapt --model " + shipped + " --recording " + data + "/S30_session2.h5 --out " + adapted.string() +
                    " --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("BatchNorm layers of ADF-Net re-estimated on"), std::string::npos) << r.err;

  const io::SafetensorsFile before = io::SafetensorsFile::read(shipped), after = io::SafetensorsFile::read(adapted);
  ASSERT_EQ(after.tensors().size(), before.tensors().size());
  int changed = 0;
  for (const auto& t : before.tensors()) {
    const auto& u = after.at(t.name);
    const bool same = std::equal(t.bytes.begin(), t.bytes.end(), u.bytes.begin(), u.bytes.end());
    if (!same) {
      ++changed;
      EXPECT_TRUE(t.name.rfind("adf.", 0) == 0 && (t.name.ends_with("running_mean") || t.name.ends_with("running_var") ||
                                                   t.name.ends_with("num_batches_tracked")))
          << t.name << " changed";
    }
  }
  EXPECT_GT(changed, 0);

  const auto metrics = dir.path() / "m.json";
  r = test::run_cli("decode --model " + adapted.string() + " --recording " + data + "/S30_session1.h5 --out " +
                    (dir.path() / "d.jsonl").string() + " --metrics " + metrics.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = nlohmann::json::parse(test::read_file(metrics));
  EXPECT_GT(m.at("labelled_windows").get<long>(), 100);
  EXPECT_GT(m.at("CA").get<double>(), 0.5);  // eight classes: chance is 1/8
}

TEST(AdaptCli, ARecordingTheModelCannotReadIsRefusedByName) {
  test::TempDir dir("adapt-cli-bad");
  const std::string data = (dir.path() / "sessions").string();
  auto r = test::run_cli("simulate --out " + data + " --profile myo --subjects 1 --sessions 1 --grasp-s 2 --rest-s 1 "
                         "--repetitions 1 --seed 32 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto out = dir.path() / "x.safetensors";
  // The 64-channel default cannot read an 8-channel armband at 200 Hz.
  r = test::run_cli("adapt --model " + (test::source_dir() / "models" / "default-midhmi.safetensors").string() + " --recording " +
                    data + "/S01_session1.h5 --out " + out.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("S01_session1.h5: sEMG at 200 Hz, the model default-midhmi.safetensors reads 2000 Hz"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace midhmi
