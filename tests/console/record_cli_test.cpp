// `midhmi record` fed by `midhmi replay` over loopback TCP, in real time:
// the labels follow the protocol's timing, the file trains and adapts a
// model, Ctrl-C leaves a valid file, and a device that drops out pauses the
// cues and marks the gap.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli_loopback.hpp"
#include "midhmi/io/recording_file.hpp"
#include "midhmi/io/safetensors.hpp"
#include "midhmi/online/guided_protocol.hpp"
#include "midhmi_test.hpp"

namespace midhmi::test {
namespace {

std::string url(const char* scheme, int port) { return std::string(scheme) + "://127.0.0.1:" + std::to_string(port); }

struct RecordRun {
  std::vector<int> ports = free_ports(3);
  Child record;
  std::vector<std::string> args(const TempDir& dir, const std::string& protocol, const std::filesystem::path& out) const {
    return {"record",          "--protocol", (dir / protocol).string(),      "--emg",          url("tcp-listen", ports[0]),
            "--hand-imu",      url("tcp-listen", ports[1]),                   "--forearm-imu",  url("tcp-listen", ports[2]),
            "--out",           out.string(), "--emg-channels",               "8",              "--subject", "new-user"};
  }
  CliResult replay(const std::filesystem::path& recording) const {
    return run_cli("replay --recording " + recording.string() + " --emg " + url("tcp", ports[0]) + " --hand-imu " + url("tcp", ports[1]) +
                   " --forearm-imu " + url("tcp", ports[2]) + " --speed 1");
  }
};

class RecordCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("record-cli");
    io::write_recording(*dir_ / "devices.h5", loopback_session(6.0));
    write_file(*dir_ / "short.json",
               R"({"name":"short","gestures":["CG","SG"],"repetitions":1,"hold_s":1.0,"rest_s":0.5,"lead_in_s":0.5})");
    write_file(*dir_ / "long.json", R"({"name":"long","gestures":["CG","SG"],"repetitions":20,"hold_s":1,"rest_s":1,"lead_in_s":0.5})");
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static TempDir* dir_;
};
TempDir* RecordCli::dir_ = nullptr;

TEST_F(RecordCli, TheLabelsFollowTheProtocolAndTheFileTrains) {
  RecordRun run;
  const auto out = *dir_ / "me.h5";
  run.record = spawn_cli(run.args(*dir_, "short.json", out), *dir_ / "record.err");
  ChildGuard guard{run.record};
  const CliResult replay = run.replay(*dir_ / "devices.h5");
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  ASSERT_EQ(wait_child(run.record, 30), 0) << read_file(*dir_ / "record.err");
  const std::string err = read_file(*dir_ / "record.err");
  // The terminal shows each cue once, in order.
  const std::size_t cg = err.find(">>> CG <<<"), sg = err.find(">>> SG <<<");
  ASSERT_NE(cg, std::string::npos) << err;
  ASSERT_NE(sg, std::string::npos) << err;
  EXPECT_LT(cg, sg);
  EXPECT_NE(err.find("complete: labels=5 gaps=0"), std::string::npos) << err;

  const io::Recording r = io::read_recording(out);
  EXPECT_EQ(r.subject, "new-user");
  ASSERT_TRUE(r.labels && r.emg && r.hand_imu && r.forearm_imu);
  EXPECT_EQ(r.labels->names, (std::vector<std::string>{"Re", "CG", "SG"}));
  EXPECT_EQ(r.emg->layout, "1x8");
  ASSERT_EQ(r.labels->size(), 5u);
  const int classes[] = {0, 1, 0, 2, 0};
  const double lengths[] = {0.5, 1.0, 0.5, 1.0, 0.5};
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(r.labels->gesture[i], classes[i]) << i;
    EXPECT_NEAR(r.labels->t_end[i] - r.labels->t_start[i], lengths[i], 1e-9) << i;
    if (i) {
      EXPECT_DOUBLE_EQ(r.labels->t_start[i], r.labels->t_end[i - 1]) << "contiguous, " << i;
    }
  }
  // The cues start with the first samples of every stream, and the samples
  // cover them: the labels are on the samples' clock.
  EXPECT_GE(r.labels->t_start[0], r.emg->t.front());
  EXPECT_LT(r.labels->t_start[0] - r.emg->t.front(), 0.3);
  EXPECT_GE(r.emg->t.back(), r.labels->t_end.back() - 0.1);
  EXPECT_GT(double(r.emg->size()), 3.0 * 2000 * 0.95);
  const auto notes = nlohmann::json::parse(r.notes);
  EXPECT_EQ(notes["guided_recording"]["protocol"]["name"], "short");
  EXPECT_EQ(notes["guided_recording"]["completed"], true);
  EXPECT_TRUE(notes["guided_recording"]["gaps"].empty());
  EXPECT_EQ(notes["guided_recording"]["devices"]["emg"], url("tcp-listen", run.ports[0]));

  // The file trains (an sEMG-only ADF-Net: 3 s of data is enough to run, not to learn).
  const CliResult train = run_cli("train --train " + out.string() + " --out " + (*dir_ / "me.safetensors").string() +
                                  " --fusion emg_only --no-force --no-stationarity --epochs 2 --validation-tail 0.3 --seed 1 --quiet");
  ASSERT_EQ(train.exit_code, 0) << train.err;
  const CliResult decode = run_cli("decode --model " + (*dir_ / "me.safetensors").string() + " --recording " + out.string() + " --out " +
                                   (*dir_ / "me.csv").string());
  EXPECT_EQ(decode.exit_code, 0) << decode.err;
}

TEST_F(RecordCli, AdaptsAParentOnWhatItRecorded) {
  RecordRun run;
  const auto out = *dir_ / "adapt.h5", model = *dir_ / "adapted.safetensors";
  auto args = run.args(*dir_, "short.json", out);
  for (const std::string& a : std::vector<std::string>{"--adapt", small_model(), "--model-out", model.string(), "--epochs", "2"}) args.push_back(a);
  run.record = spawn_cli(args, *dir_ / "adapt.err");
  ChildGuard guard{run.record};
  ASSERT_EQ(run.replay(*dir_ / "devices.h5").exit_code, 0);
  ASSERT_EQ(wait_child(run.record, 120), 0) << read_file(*dir_ / "adapt.err");
  const std::string err = read_file(*dir_ / "adapt.err");
  EXPECT_NE(err.find("adapting model_small.safetensors"), std::string::npos) << err;
  const CliResult decode = run_cli("decode --model " + model.string() + " --recording " + out.string() + " --out " + (*dir_ / "a.csv").string());
  EXPECT_EQ(decode.exit_code, 0) << decode.err;
  const auto m = io::SafetensorsFile::read(model);
  const auto meta = nlohmann::json::parse(m.metadata().at("midhmi"));
  ASSERT_TRUE(meta.contains("training")) << meta.dump();
  EXPECT_EQ(meta["training"]["parent"]["file"], "model_small.safetensors") << meta["training"].dump();
  EXPECT_DOUBLE_EQ(meta["training"]["augment"]["gain_sd"].get<double>(), 0.2) << "docs/training.md's recipe";
  EXPECT_DOUBLE_EQ(meta["training"]["augment"]["electrode_shift"].get<double>(), 0.3);
}

TEST_F(RecordCli, CtrlCLeavesAValidFileWithTheCompletedCues) {
  RecordRun run;
  const auto out = *dir_ / "stopped.h5";
  run.record = spawn_cli(run.args(*dir_, "long.json", out), *dir_ / "stopped.err");
  ChildGuard guard{run.record};
  std::thread replay([&] { run.replay(*dir_ / "devices.h5"); });
  // Past the lead-in and the first hold (the recorder says so), then Ctrl-C.
  for (int i = 0; i < 200 && read_file(*dir_ / "stopped.err").find(">>> SG <<<") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ::kill(run.record.pid, SIGINT);
  const int code = wait_child(run.record, 30);
  replay.join();
  EXPECT_EQ(code, 130) << read_file(*dir_ / "stopped.err");
  std::vector<std::string> warnings;
  const io::Recording r = io::read_recording(out, &warnings);
  EXPECT_TRUE(warnings.empty()) << "closed, not cut off";
  ASSERT_TRUE(r.labels);
  ASSERT_GE(r.labels->size(), 3u) << "lead-in, CG, rest";
  EXPECT_EQ(r.labels->gesture[1], 1);
  EXPECT_NEAR(r.labels->t_end[1] - r.labels->t_start[1], 1.0, 1e-9);
  EXPECT_LT(r.labels->size(), 81u);
  EXPECT_EQ(nlohmann::json::parse(r.notes)["guided_recording"]["completed"], false);
  EXPECT_GE(r.emg->t.back(), r.labels->t_end.back() - 0.1) << "the samples cover every label written";
}

TEST_F(RecordCli, ADeviceThatDropsOutPausesTheCuesAndTheGapIsMarked) {
  RecordRun run;
  const auto out = *dir_ / "gap.h5";
  io::write_recording(*dir_ / "first.h5", loopback_session(1.2));  // ends inside the first hold (0.5-1.5 s)
  run.record = spawn_cli(run.args(*dir_, "short.json", out), *dir_ / "gap.err");
  ChildGuard guard{run.record};
  ASSERT_EQ(run.replay(*dir_ / "first.h5").exit_code, 0);
  // The devices come back (a new connection on the same ports) after a second.
  for (int i = 0; i < 100 && read_file(*dir_ / "gap.err").find("PAUSED: paused") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_EQ(run.replay(*dir_ / "devices.h5").exit_code, 0);
  ASSERT_EQ(wait_child(run.record, 30), 0) << read_file(*dir_ / "gap.err");
  const std::string err = read_file(*dir_ / "gap.err");
  EXPECT_NE(err.find("PAUSED: paused: emg"), std::string::npos) << err;
  const io::Recording r = io::read_recording(out);
  const auto gaps = nlohmann::json::parse(r.notes)["guided_recording"]["gaps"];
  ASSERT_EQ(gaps.size(), 1u) << r.notes;
  const double g0 = gaps[0]["t_start"], g1 = gaps[0]["t_end"];
  EXPECT_GT(g1 - g0, 0.9);
  ASSERT_EQ(r.labels->size(), 5u) << "every cue once, the abandoned one started over";
  for (std::size_t i = 0; i < r.labels->size(); ++i)
    EXPECT_TRUE(r.labels->t_end[i] <= g0 || r.labels->t_start[i] >= g1) << "label " << i << " overlaps the gap";
  // No samples inside the gap beyond the silence that started it.
  long inside = 0;
  for (double t : r.emg->t) inside += t > g0 + 0.05 && t < g1 - 0.05;
  EXPECT_EQ(inside, 0);
}

TEST_F(RecordCli, BadArgumentsAreNamedAndNothingIsWritten) {
  write_file(*dir_ / "bad.json", R"({"name":"bad","gestures":["CG","CG"]})");
  auto r = run_cli("record --protocol " + (*dir_ / "bad.json").string() + " --emg tcp-listen://127.0.0.1:0 --out " +
                   (*dir_ / "never.h5").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("bad.json: protocol field 'gestures'[1] repeats 'CG'"), std::string::npos) << r.err;
  r = run_cli("record --protocol " + (*dir_ / "short.json").string() + " --emg tcp-listen://127.0.0.1:0 --out " +
              (*dir_ / "never.h5").string() + " --model-out x.safetensors");
  EXPECT_NE(r.err.find("--model-out needs --adapt PARENT"), std::string::npos) << r.err;
  write_file(*dir_ / "myo.json", R"({"name":"m","rest":"Neutral","gestures":["Hand Close"]})");
  r = run_cli("record --protocol " + (*dir_ / "myo.json").string() + " --emg tcp-listen://127.0.0.1:0 --out " + (*dir_ / "never.h5").string() +
              " --adapt " + small_model() + " --model-out x.safetensors");
  EXPECT_NE(r.err.find("the protocol's class 'Neutral' is not one of the model's"), std::string::npos) << r.err;
  // A recording is never written over.
  write_file(*dir_ / "kept.h5", "earlier");
  r = run_cli("record --protocol " + (*dir_ / "short.json").string() + " --emg tcp-listen://127.0.0.1:0 --out " + (*dir_ / "kept.h5").string());
  EXPECT_NE(r.err.find("exists already"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(*dir_ / "kept.h5"), "earlier");
  r = run_cli("record --protocol " + (*dir_ / "short.json").string() + " --emg tcp-listen://127.0.0.1:0 --out " +
              (*dir_ / "never.h5").string() + " --layout 3x3");
  EXPECT_NE(r.err.find("--layout 3x3: expected ROWSxCOLUMNS with 64 electrodes in all"), std::string::npos) << r.err;
  // A stream that cannot be opened: named, and no file is left behind.
  r = run_cli("record --protocol " + (*dir_ / "short.json").string() + " --emg bogus://127.0.0.1:7000 --out " + (*dir_ / "never.h5").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("bogus://127.0.0.1:7000"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(*dir_ / "never.h5"));
}

}  // namespace
}  // namespace midhmi::test
