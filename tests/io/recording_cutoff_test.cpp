// The cut-off guarantee, proven on real processes: a writer killed with
// SIGKILL leaves a file that reads back with every flushed sample, exact,
// and nothing that was not written; a file cut byte-wise either reads as a
// prefix of its data or is refused with an InputError naming it, never a
// crash and never wrong values.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "midhmi/core/error.hpp"
#include "midhmi/io/recording_file.hpp"
#include "midhmi_test.hpp"
#include "thrown_message.hpp"

namespace midhmi::io {
namespace {

// Sample i of every stream is a function of i, exact in float and double,
// so any prefix of a file can be checked value by value.
constexpr int kChannels = 4;
constexpr double kEmgRate = 1000.0;  // chunks of 1000 rows
constexpr double kImuRate = 250.0;   // chunks of 250 rows

double emg_t(std::size_t i) { return 5.0 + double(i) / kEmgRate; }
float emg_value(std::size_t i, int c) { return float(i * kChannels + std::size_t(c)) * 0.5f; }
double imu_t(std::size_t i) { return 5.0 + double(i) / kImuRate; }
double imu_value(std::size_t i, int k) { return double(i) * 0.25 + k; }

struct Block {
  std::vector<double> t;
  Rows<float> emg;
  Rows<double> acc, quat;
};

Block emg_block(std::size_t first, std::size_t n) {
  Block b;
  b.emg.resize(Eigen::Index(n), kChannels);
  for (std::size_t i = 0; i < n; ++i) {
    b.t.push_back(emg_t(first + i));
    for (int c = 0; c < kChannels; ++c) b.emg(Eigen::Index(i), c) = emg_value(first + i, c);
  }
  return b;
}

Block imu_block(std::size_t first, std::size_t n) {
  Block b;
  b.acc.resize(Eigen::Index(n), 3);
  b.quat.resize(Eigen::Index(n), 4);
  for (std::size_t i = 0; i < n; ++i) {
    b.t.push_back(imu_t(first + i));
    for (int k = 0; k < 3; ++k) b.acc(Eigen::Index(i), k) = imu_value(first + i, k);
    for (int k = 0; k < 4; ++k) b.quat(Eigen::Index(i), k) = imu_value(first + i, 10 + k);
  }
  return b;
}

// A writer with the two streams the proofs use, appended through helpers
// that keep count.
struct Session {
  RecordingWriter w;
  std::size_t emg = 0, imu = 0;
  explicit Session(const std::filesystem::path& p) : w(p, RecordingInfo{"S1", "cut", "test rig", ""}) {
    w.declare_emg(kChannels, kEmgRate, "2x2", 10.0);
    w.declare_imu("hand_imu", kImuRate, GravityMode::included, true, false, true);
    w.declare_labels({"Re", "CG"});
  }
  void add_emg(std::size_t n) {
    const Block b = emg_block(emg, n);
    w.append_emg(b.t, b.emg);
    emg += n;
  }
  void add_imu(std::size_t n) {
    const Block b = imu_block(imu, n);
    w.append_imu("hand_imu", b.t, b.acc, Rows<double>(), b.quat);
    imu += n;
  }
};

// Every sample of what was read is the one written, in place.
::testing::AssertionResult exact_prefix(const Recording& r) {
  if (!r.emg || !r.hand_imu) return ::testing::AssertionFailure() << "a stream is missing";
  const EmgStream& e = *r.emg;
  if (std::size_t(e.data.rows()) != e.size()) return ::testing::AssertionFailure() << "emg rows differ";
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (e.t[i] != emg_t(i)) return ::testing::AssertionFailure() << "emg t[" << i << "] = " << e.t[i];
    for (int c = 0; c < kChannels; ++c) {
      if (e.data(Eigen::Index(i), c) != emg_value(i, c))
        return ::testing::AssertionFailure() << "emg data[" << i << ", " << c << "] = " << e.data(Eigen::Index(i), c);
    }
  }
  const ImuStream& m = *r.hand_imu;
  if (std::size_t(m.acc.rows()) != m.size() || std::size_t(m.quat.rows()) != m.size() || m.has_gyro())
    return ::testing::AssertionFailure() << "imu parts differ";
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (m.t[i] != imu_t(i)) return ::testing::AssertionFailure() << "imu t[" << i << "] = " << m.t[i];
    for (int k = 0; k < 3; ++k) {
      if (m.acc(Eigen::Index(i), k) != imu_value(i, k)) return ::testing::AssertionFailure() << "acc row " << i;
    }
    for (int k = 0; k < 4; ++k) {
      if (m.quat(Eigen::Index(i), k) != imu_value(i, 10 + k)) return ::testing::AssertionFailure() << "quat row " << i;
    }
  }
  return ::testing::AssertionSuccess();
}

// Runs `child` in a forked process that must die by SIGKILL.
template <class F>
void run_killed(F&& child) {
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    try {
      child();
    } catch (...) {
      _exit(3);
    }
    _exit(4);  // the child should not get here
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit status " << (WIFEXITED(status) ? WEXITSTATUS(status) : -1);
  ASSERT_EQ(WTERMSIG(status), SIGKILL);
}

bool has_warning(const std::vector<std::string>& warnings, const std::string& text) {
  for (const auto& w : warnings) {
    if (w.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(RecordingCutoff, KilledWriterLeavesExactlyTheFlushedSamples) {
  test::TempDir dir("rec-kill");
  const auto path = dir / "s.h5";
  run_killed([&] {
    Session s(path);
    for (int k = 0; k < 25; ++k) s.add_emg(100);  // 2500 rows: 2 chunks written on their own, 500 waiting
    for (int k = 0; k < 10; ++k) s.add_imu(37);   // 370 rows: one chunk written, 120 waiting
    s.w.append_labels(std::vector<double>{5.0}, std::vector<double>{6.0}, std::vector<int>{1});
    s.w.flush();      // everything so far: 2500 emg, 370 imu, 1 label
    s.add_emg(1000);  // a full chunk: written and flushed without being asked (3500)
    s.add_emg(300);   // waiting in memory
    s.add_imu(200);   // waiting in memory
    s.w.append_labels(std::vector<double>{7.0}, std::vector<double>{8.0}, std::vector<int>{0});  // flushed at once
    raise(SIGKILL);
  });
  std::vector<std::string> warnings;
  const Recording r = read_recording(path, &warnings);
  EXPECT_EQ(r.emg->size(), 3500u);
  EXPECT_EQ(r.hand_imu->size(), 370u);
  EXPECT_EQ(r.labels->gesture, (std::vector<int>{1, 0}));
  EXPECT_EQ(r.labels->t_end, (std::vector<double>{6.0, 8.0}));
  EXPECT_TRUE(exact_prefix(r));
  EXPECT_EQ(r.subject, "S1");
  EXPECT_EQ(r.emg->layout, "2x2");
  ASSERT_FALSE(warnings.empty());
  EXPECT_EQ(warnings[0], path.string() +
                             ": the file was not closed by its writer (cut off, or still being written): each stream "
                             "is read up to its last complete row");
}

TEST(RecordingCutoff, KilledEarlyLeavesTheDeclaredStreams) {
  test::TempDir dir("rec-kill-early");
  const auto path = dir / "s.h5";
  run_killed([&] {
    Session s(path);
    s.add_emg(10);
    s.w.flush();
    s.add_emg(10);
    raise(SIGKILL);
  });
  const Recording r = read_recording(path);
  EXPECT_EQ(r.emg->size(), 10u);
  EXPECT_EQ(r.hand_imu->size(), 0u);
  EXPECT_EQ(r.labels->names, (std::vector<std::string>{"Re", "CG"}));
  EXPECT_TRUE(exact_prefix(r));

  // Flushed before any sample: every stream is there, empty.
  run_killed([&] {
    Session s(path);
    s.w.flush();
    s.add_emg(10);
    raise(SIGKILL);
  });
  const Recording empty = read_recording(path);
  EXPECT_EQ(streams_in(empty), (std::vector<std::string>{"emg", "hand_imu", "labels"}));
  EXPECT_EQ(empty.emg->size(), 0u);
  EXPECT_EQ(empty.emg->data.cols(), kChannels);
}

// Before its first write or flush the file is not in SWMR mode, and HDF5
// does not open what a killed writer left of it: refused, with the file named.
TEST(RecordingCutoff, KilledBeforeTheFirstFlushIsRefused) {
  test::TempDir dir("rec-kill-first");
  const auto path = dir / "s.h5";
  run_killed([&] {
    Session s(path);
    s.add_emg(10);
    raise(SIGKILL);
  });
  EXPECT_EQ(test::thrown_message([&] { read_recording(path); }),
            path.string() +
                ": the file is open for writing elsewhere, or its writer died "
                "before its "
                "first flush: it is not readable before it is closed");
}

// The writer is killed from outside at a moment it does not choose, mostly
// in the middle of HDF5 writes. It reports on a pipe what it had flushed.
TEST(RecordingCutoff, KilledAtRandomMomentsLeavesAnExactPrefix) {
  test::TempDir dir("rec-kill-random");
  std::mt19937 rng(20240611);
  for (int trial = 0; trial < 12; ++trial) {
    const auto path = dir / ("s" + std::to_string(trial) + ".h5");
    int fds[2];
    ASSERT_EQ(pipe(fds), 0);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      close(fds[0]);
      try {
        Session s(path);
        std::mt19937 child_rng{unsigned(trial)};
        for (std::uint64_t k = 0;; ++k) {
          s.add_emg(1 + child_rng() % 700);
          if (k % 3 == 0) s.add_imu(1 + child_rng() % 90);
          if (k % 5 == 0) {
            s.w.flush();
            const std::uint64_t counts[2] = {s.emg, s.imu};
            if (write(fds[1], counts, sizeof counts) != sizeof counts) _exit(5);
          }
        }
      } catch (...) {
        _exit(3);
      }
    }
    close(fds[1]);
    std::uint64_t counts[2] = {0, 0};
    ASSERT_EQ(read(fds[0], counts, sizeof counts), ssize_t(sizeof counts)) << "the writer did not start";
    std::this_thread::sleep_for(std::chrono::microseconds(2000 + rng() % 60000));
    kill(pid, SIGKILL);
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status)) << "trial " << trial;
    // The last complete report is the last flush the writer finished.
    std::uint64_t next[2];
    while (read(fds[0], next, sizeof next) == ssize_t(sizeof next)) std::copy(next, next + 2, counts);
    close(fds[0]);

    std::vector<std::string> warnings;
    Recording r;
    ASSERT_NO_THROW(r = read_recording(path, &warnings)) << "trial " << trial;
    EXPECT_GE(r.emg->size(), counts[0]) << "trial " << trial;
    EXPECT_GE(r.hand_imu->size(), counts[1]) << "trial " << trial;
    EXPECT_TRUE(exact_prefix(r)) << "trial " << trial;
    EXPECT_TRUE(has_warning(warnings, "was not closed by its writer")) << "trial " << trial;
  }
}

// --- Files cut byte-wise (a copy interrupted, a full disk)

void write_prefix(const std::filesystem::path& from, const std::filesystem::path& to, std::uintmax_t bytes) {
  const std::string all = test::read_file(from);
  test::write_file(to, all.substr(0, std::size_t(bytes)));
}

struct CutOutcome {
  int read = 0, refused = 0;
};

// Reads `file` cut at many offsets: every read either gives an exact
// prefix of what was written or an InputError that names the cut file.
CutOutcome cut_everywhere(const std::filesystem::path& file, const test::TempDir& dir) {
  CutOutcome out;
  const std::uintmax_t size = std::filesystem::file_size(file);
  std::vector<std::uintmax_t> offsets = {0, 1, 7, 8, 12, 48, 96, 200, 512, 1024, 2048, size - 1, size - 8};
  for (std::uintmax_t at = 4096; at < size; at += size / 23 + 1) offsets.push_back(at);
  const auto cut = dir / "cut.h5";
  for (const std::uintmax_t at : offsets) {
    write_prefix(file, cut, at);
    try {
      const Recording r = read_recording(cut);
      EXPECT_TRUE(exact_prefix(r)) << "cut at " << at;
      ++out.read;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(cut.string() + ": ", 0), 0u) << e.what();
      ++out.refused;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "cut at " << at << ": not an InputError: " << e.what();
    }
  }
  return out;
}

TEST(RecordingCutoff, TruncatedClosedFileIsRefusedWithTheFileNamed) {
  test::TempDir dir("rec-trunc");
  const auto path = dir / "s.h5";
  {
    Session s(path);
    for (int k = 0; k < 30; ++k) s.add_emg(150);
    s.add_imu(1000);
    s.w.close();
  }
  ASSERT_TRUE(exact_prefix(read_recording(path)));
  const CutOutcome out = cut_everywhere(path, dir);
  EXPECT_EQ(out.read, 0);  // a closed file knows its length: any cut is seen
  EXPECT_GT(out.refused, 20);

  write_prefix(path, dir / "cut.h5", 5000);
  std::string message =
      test::thrown_message([&] { read_recording(dir / "cut.h5"); });
  EXPECT_EQ(message.rfind((dir / "cut.h5").string() +
                              ": cannot open the file: it is truncated or "
                              "corrupt (HDF5: truncated "
                              "file: eof = 5000",
                          0),
            0u)
      << message;
}

TEST(RecordingCutoff, TruncatedKilledFileReadsAsAPrefixOrIsRefused) {
  test::TempDir dir("rec-trunc-kill");
  const auto path = dir / "s.h5";
  run_killed([&] {
    Session s(path);
    for (int k = 0; k < 30; ++k) s.add_emg(150);
    s.add_imu(1000);
    s.w.flush();
    raise(SIGKILL);
  });
  ASSERT_TRUE(exact_prefix(read_recording(path)));
  const CutOutcome out = cut_everywhere(path, dir);
  EXPECT_GT(out.refused, 0);
  EXPECT_GT(out.read + out.refused, 20);
}

TEST(RecordingCutoff, NotAnHdf5File) {
  test::TempDir dir("rec-not");
  test::write_file(dir / "a.h5", "t,x\n0,1\n");
  test::write_file(dir / "empty.h5", "");
  for (const char* name : {"a.h5", "empty.h5"}) {
    EXPECT_EQ(test::thrown_message([&] { read_recording(dir / name); }),
              (dir / name).string() + ": not an HDF5 file (no HDF5 signature)");
  }
  EXPECT_EQ(test::thrown_message([&] { read_recording(dir / "missing.h5"); }),
            (dir / "missing.h5").string() +
                ": cannot open file (no such file)");
}

}  // namespace
}  // namespace midhmi::io
