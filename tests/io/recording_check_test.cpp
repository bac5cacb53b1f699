// Recordings that are not the program's own are read in a child process
// first: a file the reader refuses is refused with the reader's message, one
// that crashes or hangs the child is refused by name as damaged, and the
// caller lives on either way.
#include "midhmi/io/recording_check.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <thread>

#include "midhmi/core/error.hpp"
#include "midhmi/io/recording_file.hpp"
#include "midhmi_test.hpp"
#include "small_session.hpp"
#include "thrown_message.hpp"

namespace midhmi::io {
namespace {

using test::thrown_message;

TEST(RecordingCheck, AGoodFilePassesAndReadsAsReadRecordingReadsIt) {
  test::TempDir dir("check-good");
  const Recording r = test::small_recording(2.0, 1);
  write_recording(dir / "s.h5", r);
  EXPECT_NO_THROW(check_recording_in_child(dir / "s.h5"));
  const Recording back = read_untrusted_recording(dir / "s.h5");
  ASSERT_TRUE(back.emg.has_value());
  EXPECT_EQ(back.emg->data, read_recording(dir / "s.h5").emg->data);
}

TEST(RecordingCheck, AFileTheReaderRefusesIsRefusedWithTheReadersMessage) {
  test::TempDir dir("check-refused");
  write_recording(dir / "s.h5", test::small_recording(2.0, 1));
  // Cut off in the middle of its metadata: not an HDF5 file any more.
  std::filesystem::resize_file(dir / "s.h5", 700);
  const std::string direct = thrown_message([&] { (void)read_recording(dir / "s.h5"); });
  ASSERT_FALSE(direct.empty());
  EXPECT_EQ(thrown_message([&] { check_recording_in_child(dir / "s.h5"); }), direct);
  EXPECT_EQ(thrown_message([&] { (void)read_untrusted_recording(dir / "nowhere.h5"); }),
            thrown_message([&] { (void)read_recording(dir / "nowhere.h5"); }));
}

TEST(RecordingCheck, AFileThatCrashesTheCheckIsReportedByNameAsDamaged) {
  const std::string m = thrown_message([] { check_in_child("bad.h5", [] { std::raise(SIGSEGV); }, std::chrono::seconds(30)); });
  EXPECT_NE(m.find("bad.h5: the file is damaged: reading it crashed a separate process (signal 11"), std::string::npos) << m;
  const std::string abort = thrown_message([] { check_in_child("worse.h5", [] { std::abort(); }, std::chrono::seconds(30)); });
  EXPECT_NE(abort.find("worse.h5: the file is damaged"), std::string::npos) << abort;
  EXPECT_NE(abort.find("signal 6"), std::string::npos) << abort;
}

TEST(RecordingCheck, AFileThatCrashesLibhdf5IsRefusedAndTheCallerLivesOn) {
  // Found by fuzz_recording (minimised): a recording whose string attribute
  // points into a damaged global heap; libhdf5 1.10's H5HG_read follows it
  // and crashes (signal 11). Read here directly, it would end this test.
  const std::filesystem::path file = test::fixtures_dir() / "recording_crashes_libhdf5.h5";
  const std::string m = thrown_message([&] { (void)read_untrusted_recording(file); });
  ASSERT_EQ(m.rfind(file.string() + ": ", 0), 0u) << m;  // refused by name, whichever libhdf5 reads it
  if (m.find("crashed") != std::string::npos) {
    EXPECT_NE(m.find(": the file is damaged: reading it crashed a separate process (signal 11"), std::string::npos) << m;
  }
  // And the program goes on: a good file still reads.
  test::TempDir dir("check-after-crash");
  write_recording(dir / "s.h5", test::small_recording(2.0, 1));
  EXPECT_NO_THROW((void)read_untrusted_recording(dir / "s.h5"));
}

TEST(RecordingCheck, AFileThatHangsTheCheckIsStoppedAndReportedAsDamaged) {
  const auto start = std::chrono::steady_clock::now();
  const std::string m = thrown_message(
      [] { check_in_child("slow.h5", [] { std::this_thread::sleep_for(std::chrono::seconds(60)); }, std::chrono::seconds(1)); });
  EXPECT_NE(m.find("slow.h5: the file is damaged: reading it took longer than 1 s"), std::string::npos) << m;
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30));  // stopped, not waited for
}

TEST(RecordingCheck, OtherFailuresOfTheCheckAreErrorsNotRefusals) {
  const std::string m = thrown_message<Error>([] { check_in_child("x.h5", [] { throw std::runtime_error("out of luck"); }, std::chrono::seconds(30)); });
  EXPECT_EQ(m, "x.h5: checking the file in a separate process failed: out of luck");
  EXPECT_THROW(check_in_child("x.h5", [] { throw std::runtime_error("no"); }, std::chrono::seconds(30)), Error);
}

}  // namespace
}  // namespace midhmi::io
