// Scores per recording: keyed by file name (no folders of the machine that
// wrote the metrics), counted over each recording's own windows.
#include <gtest/gtest.h>

#include "midhmi/train/per_recording.hpp"

namespace midhmi::train {
namespace {

TEST(PerRecording, RecordingsAreListedByFileName) {
  EXPECT_EQ(recording_key("/home/me/data/S01_session5.h5"), "S01_session5.h5");
  EXPECT_EQ(recording_key("S01_session5.h5"), "S01_session5.h5");
  EXPECT_EQ(recording_key("Male1/Test0"), "Test0");
}

TEST(PerRecording, EachRecordingsCaIsOverItsOwnWindows) {
  SessionData b, a;
  b.source = "/tmp/x/b.h5";
  a.source = "/tmp/y/a.h5";
  // Windows of b, a, b, a, a: b right 1 of 2, a right 3 of 3 (listed by name; JSON objects sort their keys).
  const std::vector<WindowRef> windows = {{&b, 0}, {&a, 0}, {&b, 1}, {&a, 1}, {&a, 2}};
  const std::vector<int> truth = {1, 2, 3, 4, 5};
  const std::vector<int> predicted = {1, 2, 0, 4, 5};
  const nlohmann::json j = per_recording_ca(windows, truth, predicted);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_DOUBLE_EQ(j.at("b.h5").at("CA").get<double>(), 0.5);
  EXPECT_EQ(j.at("b.h5").at("windows"), 2);
  EXPECT_DOUBLE_EQ(j.at("a.h5").at("CA").get<double>(), 1.0);
  EXPECT_EQ(j.at("a.h5").at("windows"), 3);
}

}  // namespace
}  // namespace midhmi::train
