// midhmi train end to end on simulated MYO-profile sessions (8 channels at
// 200 Hz: small enough to train in seconds): the model learns (test CA far
// above chance), the file loads in the Decoder, `midhmi infer` and
// `midhmi decode`, the same seed and thread count give the same bytes, and
// data that cannot train is refused with a message that names it.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "midhmi/core/version.hpp"
#include "midhmi/decoder.hpp"
#include "midhmi/io/safetensors.hpp"
#include "midhmi/models/model_file.hpp"
#include "midhmi_test.hpp"

namespace midhmi {
namespace {

using nlohmann::json;

class TrainCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("train-cli");
    const auto r = test::run_cli("simulate --out " + data().string() +
                                 " --profile myo --subjects 1 --sessions 5 --grasp-s 3 --rest-s 1.5 --seed 21 --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::filesystem::path data() { return *dir_ / "sessions"; }
  static std::filesystem::path path(const std::string& name) { return *dir_ / name; }
  static std::string session(int k) { return (data() / ("S01_session" + std::to_string(k) + ".h5")).string(); }

  static test::TempDir* dir_;
};
test::TempDir* TrainCli::dir_ = nullptr;

TEST_F(TrainCli, TrainsEveryNetworkAndTheFileDecodes) {
  const auto model = path("full.safetensors"), metrics = path("full.json");
  const auto r = test::run_cli("train --data " + data().string() + " --out " + model.string() + " --metrics " + metrics.string() +
                               " --epochs 12 --force-epochs 3 --zupt-epochs 2 --threads 2 --seed 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // A progress line per epoch, on stderr.
  EXPECT_NE(r.err.find("adf        epoch  12/12"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("items/s"), std::string::npos);
  EXPECT_NE(r.err.find("3 training, 1 validation, 1 test recordings"), std::string::npos) << r.err;

  const json m = json::parse(test::read_file(metrics));
  EXPECT_EQ(m.at("split"), "test");
  // Eight classes: chance is 1/8 (rest, the largest class, is 36 % of the windows).
  EXPECT_GT(m.at("gesture").at("CA").get<double>(), 0.45);
  long total = 0;
  for (const auto& row : m.at("gesture").at("confusion_matrix"))
    for (const auto& v : row) total += v.get<long>();
  EXPECT_EQ(total, m.at("gesture").at("windows").get<long>());
  // One force network per grasp gesture, none for rest.
  EXPECT_EQ(m.at("force").size(), 7u);
  EXPECT_FALSE(m.at("force").contains("Re"));
  for (const auto& [g, f] : m.at("force").items()) {
    EXPECT_GT(f.at("windows").get<long>(), 0) << g;
    EXPECT_TRUE(std::isfinite(f.at("RMSE_N").get<double>())) << g;
  }
  // The simulator's hand_stationary truth labels the MLP.
  EXPECT_GT(m.at("stationarity").at("accuracy").get<double>(), 0.9);

  auto loaded = models::Model<float>::load(model);
  ASSERT_NE(loaded.adf(), nullptr);
  EXPECT_EQ(loaded.mcf_gestures().size(), 7u);
  EXPECT_NE(loaded.zupt(), nullptr);
  EXPECT_EQ(loaded.metadata().window.length, 15);  // 75 ms at 200 Hz
  EXPECT_EQ(loaded.metadata().window.step, 8);
  EXPECT_EQ(loaded.metadata().extra.at("training").at("seed"), 3);
  EXPECT_EQ(loaded.metadata().extra.at("training").at("midhmi"), kVersionString);  // the version that wrote it
  // Provenance names the recordings by file name, not by this machine's folders.
  const auto& splits = loaded.metadata().extra.at("training").at("splits");
  EXPECT_EQ(splits.at("train"), json({"S01_session1.h5", "S01_session2.h5", "S01_session3.h5"}));
  EXPECT_EQ(splits.at("test"), json({"S01_session5.h5"}));
  EXPECT_TRUE(m.at("gesture").at("per_recording").contains("S01_session5.h5")) << "the metrics name them alike";
  for (const char* baseline : {"LDA", "RF"})
    EXPECT_TRUE(m.at("baselines").at(baseline).at("per_recording").contains("S01_session5.h5")) << baseline << " names them alike too";
  const Decoder d = Decoder::from_file(model);
  EXPECT_EQ(d.class_names().size(), 8u);

  // Decoding the test session through the live Decoder scores like training's test split.
  const auto decoded = test::run_cli("decode --model " + model.string() + " --recording " + session(5) + " --out " +
                                     path("decoded.csv").string() + " --metrics " + path("decode.json").string());
  ASSERT_EQ(decoded.exit_code, 0) << decoded.err;
  const json dm = json::parse(test::read_file(path("decode.json")));
  EXPECT_GT(dm.at("ca_raw").get<double>(), 0.4);

  // midhmi infer runs the trained ADF-Net on windows from a file.
  io::SafetensorsWriter in;
  std::vector<float> emg(2 * 8 * 15, 10.0f), quat(2 * 4 * 15, 0.0f);
  for (std::size_t i = 0; i < quat.size(); i += 4) quat[i] = 1.0f;  // rows w: a neutral wrist
  in.add<float>("emg", {2, 8, 15}, emg);
  in.add<float>("quat", {2, 4, 15}, quat);
  in.write(path("in.safetensors"));
  const auto inf = test::run_cli("infer --model " + model.string() + " --network adf --input " + path("in.safetensors").string() +
                                 " --output " + path("out.safetensors").string());
  ASSERT_EQ(inf.exit_code, 0) << inf.err;
  const auto out = io::SafetensorsFile::read(path("out.safetensors"));
  EXPECT_EQ(out.at("logits").shape, (std::vector<std::int64_t>{2, 8}));
}

TEST_F(TrainCli, SameSeedAndThreadsGiveTheSameBytes) {
  const std::string common = "train --train " + session(1) + "," + session(2) + " --test " + session(3) +
                             " --epochs 2 --force-epochs 1 --zupt-epochs 1 --threads 2 --quiet";
  for (const char* name : {"a", "b"}) {
    const auto r = test::run_cli(common + " --seed 5 --out " + path(std::string(name) + ".safetensors").string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err.find("epoch"), std::string::npos) << "--quiet prints no progress";
  }
  const auto r = test::run_cli(common + " --seed 6 --out " + path("c.safetensors").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string a = test::read_file(path("a.safetensors")), b = test::read_file(path("b.safetensors")),
                    c = test::read_file(path("c.safetensors"));
  ASSERT_GT(a.size(), 10000u);
  EXPECT_TRUE(a == b) << "the same seed and thread count must give the same file";
  EXPECT_FALSE(a == c) << "another seed gives other weights";
}

// --scratch keeps the aligned sessions in a scratch file, read back a
// window at a time: the same model byte for byte, with every reader of the
// rows in play (augmentation with shifts, percentiles, per-recording
// ranges, the baselines), and nothing left in the directory.
TEST_F(TrainCli, AScratchFileGivesTheSameBytesAsMemory) {
  const std::string common = "train --train " + session(1) + "," + session(2) + " --test " + session(3) +
                             " --epochs 2 --force-epochs 1 --zupt-epochs 1 --threads 2 --quiet --seed 5"
                             " --augment-gain 0.2 --augment-shift 0.02 --augment-electrode-shift 1 --augment-noise-snr 20"
                             " --norm-percentiles 0.1,99.9 --normalise-per-recording";
  const auto scratch = path("scratch");
  std::filesystem::create_directories(scratch);
  const auto memory = test::run_cli(common + " --out " + path("memory.safetensors").string() + " --metrics " + path("memory.json").string());
  ASSERT_EQ(memory.exit_code, 0) << memory.err;
  const auto spilled = test::run_cli(common + " --scratch " + scratch.string() + " --out " + path("spilled.safetensors").string() +
                                     " --metrics " + path("spilled.json").string());
  ASSERT_EQ(spilled.exit_code, 0) << spilled.err;
  const std::string a = test::read_file(path("memory.safetensors")), b = test::read_file(path("spilled.safetensors"));
  ASSERT_GT(a.size(), 10000u);
  EXPECT_TRUE(a == b) << "the scratch file must change no byte of the model";
  const json ma = json::parse(test::read_file(path("memory.json"))), mb = json::parse(test::read_file(path("spilled.json")));
  EXPECT_EQ(ma.at("gesture"), mb.at("gesture"));
  EXPECT_EQ(ma.at("baselines"), mb.at("baselines"));
  EXPECT_TRUE(std::filesystem::is_empty(scratch)) << "the scratch file is unlinked";

  const auto missing = test::run_cli(common + " --scratch " + (scratch / "nope").string() + " --out " + path("x.safetensors").string());
  EXPECT_EQ(missing.exit_code, 2) << missing.err;
  EXPECT_NE(missing.err.find("--scratch " + (scratch / "nope").string() + ": not a directory"), std::string::npos) << missing.err;
}

TEST_F(TrainCli, ExplicitSplitsWithoutValidationHoldOutSegmentTails) {
  const auto r = test::run_cli("train --train " + session(1) + "," + session(2) + " --out " + path("tails.safetensors").string() +
                               " --metrics " + path("tails.json").string() + " --epochs 2 --no-force --no-stationarity --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("validation: the last 20 % of every labelled segment"), std::string::npos) << r.err;
  const json m = json::parse(test::read_file(path("tails.json")));
  EXPECT_EQ(m.at("split"), "validation (tails)");
  EXPECT_FALSE(m.contains("force"));
  auto loaded = models::Model<float>::load(path("tails.safetensors"));
  EXPECT_TRUE(loaded.mcf_gestures().empty());
  EXPECT_EQ(loaded.zupt(), nullptr);
}

TEST_F(TrainCli, DataThatCannotTrainIsRefusedByName) {
  // Two sessions of one subject cannot split 3:1:1.
  const auto few_dir = path("few");
  std::filesystem::create_directories(few_dir);
  std::filesystem::copy_file(session(1), few_dir / "S01_session1.h5");
  std::filesystem::copy_file(session(2), few_dir / "S01_session2.h5");
  auto r = test::run_cli("train --data " + few_dir.string() + " --out " + path("x.safetensors").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("S01"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("needs at least 3"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("x.safetensors")));

  r = test::run_cli("train --train " + path("absent.h5").string() + " --out " + path("x.safetensors").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("absent.h5"), std::string::npos) << r.err;

  r = test::run_cli("train --data " + data().string() + " --train " + session(1) + " --out " + path("x.safetensors").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("exactly one of --data, --train or --imu-csv"), std::string::npos) << r.err;

  r = test::run_cli("train --train " + session(1) + " --epochs 0 --out " + path("x.safetensors").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--epochs must be at least 1"), std::string::npos) << r.err;

  r = test::run_cli("train --train " + session(1) + " --baseline-windows -5 --out " + path("x.safetensors").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--baseline-windows: a count of windows (0: all), got -5"), std::string::npos) << r.err;

  r = test::run_cli("train --train " + session(1) + " --validation-tail 1 --out " + path("x.safetensors").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--validation-tail must lie in [0, 1)"), std::string::npos) << r.err;
}

TEST_F(TrainCli, AdaptingAParentRefusesAnotherArchitectureAndReportsTheBaselines) {
  const auto parent = path("parent.safetensors");
  auto r = test::run_cli("train --train " + session(1) + "," + session(2) + " --fusion emg_only --no-force --no-stationarity "
                         "--window 0.26 --step 0.05 --epochs 2 --threads 2 --quiet --out " + parent.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The last line puts the network beside LDA and the random forest on the same windows.
  EXPECT_NE(r.err.find("(LDA "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(", RF "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("on the same windows)"), std::string::npos) << r.err;

  r = test::run_cli("train --init " + parent.string() + " --train " + session(3) + " --kernel 7 --out " + path("k.safetensors").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--kernel 7 conflicts with --init " + parent.string() + ": the parent model has 5"), std::string::npos) << r.err;
  r = test::run_cli("train --init " + parent.string() + " --train " + session(3) + " --window 0.075 --out " + path("w.safetensors").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--window 0.075 conflicts"), std::string::npos) << r.err;
  r = test::run_cli("train --train " + session(3) + " --adapt head --out " + path("h.safetensors").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--adapt adapts a parent model: it needs --init"), std::string::npos) << r.err;

  const auto child = path("child.safetensors"), metrics = path("child.json");
  r = test::run_cli("train --init " + parent.string() + " --train " + session(3) + " --test " + session(4) +
                    " --no-force --no-stationarity --adapt head --epochs 2 --threads 2 --quiet --out " + child.string() +
                    " --metrics " + metrics.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto loaded = models::Model<float>::load(child);
  EXPECT_EQ(loaded.metadata().window.length, 52);  // the parent's 260 ms
  EXPECT_EQ(loaded.metadata().extra.at("training").at("parent").at("file"), "parent.safetensors");
  const json m = json::parse(test::read_file(metrics));
  EXPECT_TRUE(m.at("baselines").contains("LDA"));

  // The same comparison without a network, on any recordings.
  r = test::run_cli("eval-baselines --train " + session(1) + "," + session(2) + " --test " + session(4) +
                    " --window 0.26 --step 0.05 --classifiers LDA,RF");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| LDA | "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| RF | "), std::string::npos) << r.out;
}

TEST_F(TrainCli, StationarityMlpAloneFromImuCsv) {
  // A hand that rests and moves in alternation, with the 0/1 column.
  std::string csv = "t,ax,ay,az,gx,gy,gz,zv\n";
  for (int k = 0; k < 4000; ++k) {
    const double t = k / 200.0;
    const bool moving = (k / 100) % 2 == 1;
    const double a = moving ? 3.0 * std::sin(20 * t) : 0.0, w = moving ? 2.0 * std::cos(15 * t) : 0.0;
    csv += std::to_string(t) + "," + std::to_string(a) + ",0.1," + std::to_string(9.81 + 0.5 * a) + "," + std::to_string(w) +
           ",0,0.01," + (moving ? "0" : "1") + "\n";
  }
  test::write_file(path("trial.csv"), csv);
  const auto r = test::run_cli("train --imu-csv " + path("trial.csv").string() + " --label-column zv --zupt-epochs 5 --out " +
                               path("zupt.safetensors").string() + " --metrics " + path("zupt.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json m = json::parse(test::read_file(path("zupt.json")));
  EXPECT_GT(m.at("stationarity").at("accuracy").get<double>(), 0.9);
  auto loaded = models::Model<float>::load(path("zupt.safetensors"));
  EXPECT_EQ(loaded.adf(), nullptr);
  EXPECT_NE(loaded.zupt(), nullptr);

  // midhmi pose runs it as the stationarity detector: its decisions follow the labels.
  const auto pose = test::run_cli("pose --input " + path("trial.csv").string() + " --output " + path("pose.csv").string() +
                                  " --detector mlp --model " + path("zupt.safetensors").string());
  ASSERT_EQ(pose.exit_code, 0) << pose.err;
  const std::string rows = test::read_file(path("pose.csv"));
  std::istringstream lines(rows);
  std::string line;
  std::getline(lines, line);  // header: ..., s last
  long agree = 0, n = 0;
  for (int k = 0; std::getline(lines, line); ++k) {
    const bool moving = (k / 100) % 2 == 1;
    agree += (line.back() == '1') == !moving;
    ++n;
  }
  EXPECT_EQ(n, 4000);
  EXPECT_GT(double(agree) / double(n), 0.9);
  const auto no_model = test::run_cli("pose --input " + path("trial.csv").string() + " --output - --detector mlp");
  EXPECT_EQ(no_model.exit_code, 2);
  EXPECT_NE(no_model.err.find("--detector mlp needs --model"), std::string::npos) << no_model.err;

  // Without the column the file cannot label the MLP.
  const auto bad = test::run_cli("train --imu-csv " + path("trial.csv").string() + " --out " + path("y.safetensors").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("stationary"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace midhmi
