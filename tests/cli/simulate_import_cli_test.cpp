// midhmi simulate and midhmi import end to end.
#include <gtest/gtest.h>

#include <thread>

#include "midhmi/io/myo_dataset.hpp"
#include "midhmi/io/recording_file.hpp"
#include "midhmi_test.hpp"

namespace midhmi {
namespace {

TEST(SimulateCli, WritesOneRecordingPerSessionByteIdenticalForASeed) {
  test::TempDir a("sim-a"), b("sim-b");
  const std::string args = " --subjects 2 --sessions 2 --grasp-s 2 --rest-s 0.5 --seed 11 --quiet --out ";
  ASSERT_EQ(test::run_cli("simulate" + args + a.path().string()).exit_code, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // file times would differ now
  ASSERT_EQ(test::run_cli("simulate" + args + b.path().string()).exit_code, 0);
  for (const char* name : {"S01_session1.h5", "S01_session2.h5", "S02_session1.h5", "S02_session2.h5"}) {
    ASSERT_TRUE(std::filesystem::exists(a / name)) << name;
    EXPECT_EQ(test::read_file(a / name), test::read_file(b / name)) << name;
  }
  const io::Recording r = io::read_recording(a / "S02_session2.h5");
  EXPECT_EQ(r.subject, "S02");
  EXPECT_EQ(r.session, "session2");
  EXPECT_EQ(io::streams_in(r), (std::vector<std::string>{"emg", "hand_imu", "forearm_imu", "force", "mocap", "labels", "truth"}));
  EXPECT_EQ(r.emg->channels(), 64);
  EXPECT_EQ(r.truth->constants.at("q_offset").size(), 4u);
  const auto myo = test::run_cli("simulate --subjects 1 --sessions 1 --grasp-s 2 --rest-s 0.5 --profile myo --quiet --out " +
                                 (a / "myo").string());
  ASSERT_EQ(myo.exit_code, 0) << myo.err;
  EXPECT_EQ(io::read_recording(a / "myo" / "S01_session1.h5").emg->channels(), 8);
  EXPECT_EQ(test::run_cli("simulate --out x --profile emotiv").exit_code, 2);
}

TEST(ImportCli, MyoArmbandDatasetBecomesOneRecordingPerSession) {
  MIDHMI_REQUIRE_SHARED_DATA("myo-armband-evaluation");
  test::TempDir out("import-myo");
  const auto root = test::shared_data_dir() / "myo-armband-evaluation";
  const auto r = test::run_cli("import myo-armband-dataset " + root.string() + " --out " + out.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(out.path()), std::filesystem::directory_iterator{}), 54);
  const io::Recording file = io::read_recording(out / "Male3_Test1.h5");
  const io::Recording direct = io::read_myo_session(root / "Male3" / "Test1", "Male3", "Test1");
  EXPECT_EQ(file.emg->data, direct.emg->data);
  EXPECT_EQ(file.emg->t, direct.emg->t);
  EXPECT_EQ(file.labels->gesture, direct.labels->gesture);
  EXPECT_EQ(file.labels->names, io::myo_dataset_gestures());
}

TEST(ImportCli, CsvFilesWithLabelsAndBadInput) {
  test::TempDir dir("import-csv");
  test::write_file(dir / "rest.csv", "emg_0,emg_1\n1,2\n3,4\n");
  test::write_file(dir / "grasp.csv", "emg_0,emg_1\n5,6\n7,8\n9,10\n");
  const auto r = test::run_cli("import csv " + (dir / "rest.csv").string() + "," + (dir / "grasp.csv").string() +
                               " --rate 1000 --file-labels Re,CG --subject P1 --session day1 --out " + (dir / "out.h5").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::Recording rec = io::read_recording(dir / "out.h5");
  EXPECT_EQ(rec.subject, "P1");
  EXPECT_EQ(rec.emg->size(), 5u);
  EXPECT_EQ(rec.emg->data(4, 1), 10.0f);
  EXPECT_EQ(rec.labels->names, (std::vector<std::string>{"Re", "CG"}));
  test::write_file(dir / "bad.csv", "emg_0,emg_1\n1,2\n3,x\n");
  const auto bad = test::run_cli("import csv " + (dir / "bad.csv").string() + " --rate 1000 --out " + (dir / "bad.h5").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("bad.csv:3: column 'emg_1': 'x' is not a number"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.h5"));
  EXPECT_EQ(test::run_cli("import dicom x").exit_code, 2);
}

}  // namespace
}  // namespace midhmi
