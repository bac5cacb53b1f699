// midhmi decode end to end on a recording shaped for the small test model.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "midhmi/geometry/so3.hpp"
#include "midhmi/io/csv.hpp"
#include "midhmi/io/recording_file.hpp"
#include "midhmi_test.hpp"

namespace midhmi {
namespace {

io::Recording recording() {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0, 30);
  io::Recording r;
  r.subject = "P";
  r.session = "s";
  io::EmgStream e;
  e.rate_hz = 2000;
  e.data.resize(4000, 8);
  for (int k = 0; k < 4000; ++k) {
    e.t.push_back(k / 2000.0);
    for (int c = 0; c < 8; ++c) e.data(k, c) = float(n(rng));
  }
  r.emg = e;
  for (auto* s : {&r.hand_imu, &r.forearm_imu}) {
    io::ImuStream imu;
    imu.rate_hz = 400;
    imu.acc.resize(800, 3);
    imu.gyro.resize(800, 3);
    imu.quat.resize(800, 4);
    for (int k = 0; k < 800; ++k) {
      imu.t.push_back(k / 400.0);
      imu.acc.row(k) << 0, 0, 9.80665;
      imu.gyro.row(k) << 0, 0, 0;
      const Quatd q = so3::exp(Eigen::Vector3d(0, 0, 0.3 * std::sin(k / 400.0)));
      imu.quat.row(k) << q.w(), q.x(), q.y(), q.z();
    }
    *s = imu;
  }
  io::MocapStream m;
  m.position = io::Rows<double>::Zero(200, 3);
  m.quat.resize(200, 4);
  for (int k = 0; k < 200; ++k) {
    m.t.push_back(k / 100.0);
    const Quatd q = so3::exp(Eigen::Vector3d(0, 0, 0.3 * std::sin(k / 100.0)));
    m.quat.row(k) << q.w(), q.x(), q.y(), q.z();
  }
  r.mocap = m;
  io::ForceStream f;
  for (int k = 0; k < 20; ++k) {
    f.t.push_back(k / 10.0);
    f.value.push_back(k < 10 ? 0.0 : 12.0);
  }
  r.force = f;
  io::LabelStream l;
  l.names = {"Re", "CG", "SG", "LG", "HG", "PP", "TP", "LP"};
  l.t_start = {0.0, 1.0};
  l.t_end = {1.0, 2.0};
  l.gesture = {0, 1};
  r.labels = l;
  return r;
}

TEST(DecodeCli, WritesOneRowPerWindowAndMetrics) {
  test::TempDir dir("decode");
  io::write_recording(dir / "r.h5", recording());
  const std::string model = (test::fixtures_dir() / "model_small.safetensors").string();
  const auto r = test::run_cli("decode --model " + model + " --recording " + (dir / "r.h5").string() + " --out " +
                               (dir / "d.csv").string() + " --metrics " + (dir / "m.json").string() +
                               " --estimator soft-zupt");  // its orientation is the IMU's own (the EKF estimates its own)
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto csv = io::CsvTable::read(dir / "d.csv");
  EXPECT_EQ(csv.rows(), std::size_t((4000 - 15) / 8 + 1));
  EXPECT_TRUE(csv.has_column("p_CG"));
  EXPECT_TRUE(csv.has_column("robot_qw"));
  for (std::size_t i = 0; i < csv.rows(); ++i) {
    double p = 0;
    for (const char* c : {"p_Re", "p_CG", "p_SG", "p_LG", "p_HG", "p_PP", "p_TP", "p_LP"}) p += csv.value(i, csv.column_index(c));
    if (csv.value(i, csv.column_index("valid")) == 1) {
      ASSERT_NEAR(p, 1.0, 1e-6) << "row " << i;
    }
  }
  const auto m = nlohmann::json::parse(test::read_file(dir / "m.json"));
  EXPECT_EQ(m.at("windows").get<long>(), long(csv.rows()));
  EXPECT_GE(m.at("ca_debounced").get<double>(), 0.0);
  EXPECT_LE(m.at("ca_debounced").get<double>(), 1.0);
  EXPECT_EQ(m.at("transitions").get<int>(), 1);
  EXPECT_GT(m.at("labelled_windows").get<long>(), 400);
  // The orientation is the IMU's own (identity q_offset), and motion capture agrees with it.
  EXPECT_LT(m.at("orientation_error_deg").get<double>(), 0.5);
  EXPECT_EQ(m.at("confusion").size(), 8u);
}

// --out naming a pipe (or /dev/null) writes into it: a temporary file
// renamed onto it would replace it (as root, /dev/null itself).
TEST(DecodeCli, WritesIntoAPipeInPlace) {
  test::TempDir dir("decode-fifo");
  io::write_recording(dir / "r.h5", recording());
  const auto fifo = dir / "decoded.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] {
    std::ifstream in(fifo, std::ios::binary);
    got.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  });
  const auto r = test::run_cli("decode --model " + (test::fixtures_dir() / "model_small.safetensors").string() + " --recording " +
                               (dir / "r.h5").string() + " --out " + fifo.string());
  if (!std::filesystem::is_fifo(fifo)) {
    reader.detach();  // it waits on the pipe that was replaced
    FAIL() << "the pipe was replaced by a file";
  }
  if (r.exit_code != 0) {  // the reader still waits for a writer: give it one that closes at once
    const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd >= 0) ::close(fd);
  }
  reader.join();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "decoded.fifo.partial"));
  EXPECT_EQ(got.rfind("t,window,valid,", 0), 0u) << got.substr(0, 80);
  EXPECT_EQ(std::count(got.begin(), got.end(), '\n'), long(1 + (4000 - 15) / 8 + 1)) << "the header and one row per window";
}

TEST(DecodeCli, ARecordingThatDoesNotFitTheModelIsNamed) {
  test::TempDir dir("decode-bad");
  io::Recording rec = recording();
  rec.emg->data.conservativeResize(4000, 6);
  io::write_recording(dir / "r.h5", rec);
  const auto r = test::run_cli("decode --model " + (test::fixtures_dir() / "model_small.safetensors").string() + " --recording " +
                               (dir / "r.h5").string() + " --out " + (dir / "d.csv").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("stream 'emg' has 6 channels, the model reads 8"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "d.csv"));
}

TEST(DecodeCli, BadGestureOptionsAreNamed) {
  test::TempDir dir("decode-options");
  io::write_recording(dir / "r.h5", recording());
  const std::string common = "decode --model " + (test::fixtures_dir() / "model_small.safetensors").string() + " --recording " +
                             (dir / "r.h5").string() + " --out " + (dir / "d.csv").string();
  const auto policy = test::run_cli(common + " --gesture-policy vote");
  EXPECT_EQ(policy.exit_code, 2);
  EXPECT_NE(policy.err.find("vote"), std::string::npos) << policy.err;
  EXPECT_NE(policy.err.find("evidence"), std::string::npos) << policy.err;
  const auto restart = test::run_cli(common + " --evidence-restart -1");
  EXPECT_EQ(restart.exit_code, 2);
  EXPECT_NE(restart.err.find("--evidence-restart must be 0 (never) or more windows"), std::string::npos) << restart.err;
  for (const char* margin : {"-1", "nan"}) {
    const auto m = test::run_cli(common + " --evidence-margin " + margin);
    EXPECT_EQ(m.exit_code, 2) << margin;
    EXPECT_NE(m.err.find("--evidence-margin must be 0 (none) or more nats"), std::string::npos) << m.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "d.csv"));
}

}  // namespace
}  // namespace midhmi
