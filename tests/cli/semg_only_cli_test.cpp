// A gesture-only set-up: a real MYO recording (sEMG and labels, no IMU, as
// `midhmi import myo-armband-dataset` gives it), a model trained on sEMG
// alone, then `midhmi decode`: every window has its gesture and grip
// decoded and is valid, no pose is asked for, and the metrics score the
// gestures.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "midhmi/decoder.hpp"
#include "midhmi/io/csv.hpp"
#include "midhmi/io/recording_file.hpp"
#include "midhmi_test.hpp"

namespace midhmi {
namespace {

TEST(SemgOnlyCli, AnArmbandAloneGetsGesturesDecodedAndScored) {
  MIDHMI_REQUIRE_SHARED_DATA("myo-armband-evaluation");
  test::TempDir dir("semg-only");
  const auto root = test::shared_data_dir() / "myo-armband-evaluation";
  std::filesystem::create_directories(dir / "data");
  std::filesystem::create_directory_symlink(root / "Male3", dir / "data" / "Male3");  // one subject of the data set
  auto r = test::run_cli("import myo-armband-dataset " + (dir / "data").string() + " --out " + dir.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto train = dir / "Male3_training0.h5", test_file = dir / "Male3_Test0.h5";
  ASSERT_FALSE(io::read_recording(test_file).hand_imu.has_value()) << "sEMG and labels only";
  r = test::run_cli("train --train " + train.string() + " --test " + test_file.string() + " --out " + (dir / "m.safetensors").string() +
                    " --fusion emg_only --no-force --no-stationarity --window 0.26 --step 0.05 --epochs 4 --threads 2 --seed 1 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = test::run_cli("decode --model " + (dir / "m.safetensors").string() + " --recording " + test_file.string() + " --out " +
                    (dir / "d.csv").string() + " --metrics " + (dir / "m.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::CsvTable d = io::CsvTable::read(dir / "d.csv");
  ASSERT_GT(d.rows(), 1000u);
  long valid = 0;
  for (std::size_t i = 0; i < d.rows(); ++i) {
    const bool is_valid = d.value(i, d.column_index("valid")) == 1;
    valid += is_valid;
    ASSERT_EQ(d.value(i, d.column_index("pose_valid")), 0) << "no hand IMU, no pose";
    const int flags = int(d.value(i, d.column_index("flags")));
    // The import joins the repetitions with gaps: the windows across a join
    // are the only invalid ones, and they say so.
    ASSERT_EQ(flags, is_valid ? 0 : int(kGapInWindow)) << "window " << i << ": only a gap may invalidate it (no no_pose flag)";
  }
  EXPECT_GT(valid, long(d.rows()) * 9 / 10) << "all but the windows across the recording's joins";
  const auto m = nlohmann::json::parse(test::read_file(dir / "m.json"));
  EXPECT_GT(m.at("labelled_windows").get<long>(), 1000);
  EXPECT_GT(m.at("CA").get<double>(), 0.5) << "seven gestures: chance is 1/7";
  // The session's repetitions are joined with gaps, one gesture each, no
  // rest between: a gap ends the hold, so the decided gesture follows each
  // repetition and is right at least as often as each window's arg-max
  // (it was 0.49 against 0.75 when one gesture's evidence held the next).
  EXPECT_GE(m.at("CA").get<double>(), m.at("CA_argmax").get<double>());
  EXPECT_EQ(m.at("pose_samples"), 0);
}

}  // namespace
}  // namespace midhmi
