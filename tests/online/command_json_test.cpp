// The JSON-lines command format: a known output gives a known line, and
// the decoder reads back exactly what the encoder wrote.
#include "midhmi/online/command_json.hpp"

#include <gtest/gtest.h>

#include "midhmi/core/error.hpp"

namespace midhmi::online {
namespace {

const std::vector<std::string> kClasses = {"Re", "CG", "SG"};

DecoderOutput output() {
  DecoderOutput o;
  o.t = 1.2345;
  o.window = 307;
  o.valid = true;
  o.gesture_valid = true;
  o.probabilities = Eigen::Vector3f(0.25f, 0.7f, 0.05f);
  o.predicted = 1;
  o.gesture = 1;
  o.force_estimate = 11.8;
  o.grip_force = 12.1;
  o.pose_valid = true;
  o.hand_position = Eigen::Vector3d(0.12, -0.03, 0.25);
  o.hand_orientation = Quatd::from_wxyz(1, 0, 0, 0);
  o.delta_p = Eigen::Vector3d(0.001, 0, 0);
  o.robot_position = Eigen::Vector3d(0.42, 0.1, 0.3);
  o.robot_orientation = Quatd::from_wxyz(0, 1, 0, 0);
  return o;
}

TEST(CommandJson, AKnownOutputGivesAKnownLine) {
  std::string line;
  format_command(line, output(), kClasses, CommandContext{2, 0.0021});
  EXPECT_EQ(line,
            "{\"t\":1.2345,\"window\":307,\"valid\":true,\"flags\":[],\"reason\":\"ok\",\"gesture_valid\":true,\"predicted\":1,\"gesture\":\"CG\","
            "\"gesture_index\":1,\"probabilities\":{\"Re\":0.25,\"CG\":0.7,\"SG\":0.05},\"force_estimate\":11.8,"
            "\"grip_force\":12.1,\"pose_valid\":true,\"hand_position\":[0.12,-0.03,0.25],\"hand_orientation\":[1,0,0,0],"
            "\"delta_p\":[0.001,0,0],\"robot_position\":[0.42,0.1,0.3],\"robot_orientation\":[0,1,0,0],\"concealed\":2,"
            "\"latency_s\":0.0021}\n");
}

TEST(CommandJson, FlagsAreNamedInBitOrderAndAHoldHasNoLatency) {
  DecoderOutput o = output();
  o.valid = false;
  o.window = -1;
  o.flags = kEmgSilent | kNoPose;
  std::string line;
  format_command(line, o, kClasses, CommandContext{});
  EXPECT_NE(line.find("\"flags\":[\"emg_silent\",\"no_pose\"],\"reason\":\"emg_silent,no_pose\""), std::string::npos) << line;
  EXPECT_NE(line.find("\"latency_s\":null}"), std::string::npos) << line;
  EXPECT_EQ(describe_flags(o.flags), "emg_silent,no_pose");
}

TEST(CommandJson, ReadsBackWhatItWroteExactly) {
  DecoderOutput o = output();
  o.t = 0.1 + 0.2;  // a value whose shortest text has 17 digits
  o.hand_position.x() = 1.0 / 3.0;
  o.flags = kGapInWindow;
  o.valid = false;
  std::string line;
  format_command(line, o, kClasses, CommandContext{0, 1e-3});
  const Command c = parse_command(line);
  EXPECT_EQ(c.t, o.t);
  EXPECT_EQ(c.window, 307);
  EXPECT_FALSE(c.valid);
  EXPECT_EQ(c.flags, std::vector<std::string>{"gap"});
  EXPECT_EQ(c.reason, "gap");
  EXPECT_EQ(c.gesture, "CG");
  EXPECT_EQ(c.gesture_index, 1);
  ASSERT_EQ(c.probabilities.size(), 3u);
  EXPECT_EQ(c.probabilities[0].first, "Re");  // the model's order, not alphabetical
  EXPECT_EQ(c.probabilities[2].first, "SG");
  EXPECT_EQ(float(c.probabilities[1].second), 0.7f);
  EXPECT_EQ(c.hand_position.x(), 1.0 / 3.0);
  EXPECT_EQ(c.robot_orientation.x(), 1.0);
  EXPECT_EQ(c.grip_force, 12.1);
  ASSERT_TRUE(c.latency_s.has_value());
  EXPECT_EQ(*c.latency_s, 1e-3);
}

TEST(CommandJson, ASessionWithoutAHandPoseHasNullPoseAndTarget) {
  DecoderOutput o = output();
  o.has_pose = false;
  o.pose_valid = false;
  std::string line;
  format_command(line, o, kClasses, CommandContext{});
  EXPECT_NE(line.find("\"hand_position\":null,\"hand_orientation\":null,\"delta_p\":null,\"robot_position\":null,"
                      "\"robot_orientation\":null"),
            std::string::npos)
      << line;
  const Command c = parse_command(line);
  EXPECT_FALSE(c.has_pose);
  EXPECT_TRUE(c.gesture_valid);
  EXPECT_EQ(c.grip_force, 12.1);
}

TEST(CommandJson, ANameWithQuotesCannotBreakTheLine) {
  const std::vector<std::string> odd = {"a\"b", "back\\slash", "c"};
  std::string line;
  DecoderOutput o = output();
  format_command(line, o, odd, CommandContext{});
  const Command c = parse_command(line);
  EXPECT_EQ(c.gesture, "back\\slash");
  EXPECT_EQ(c.probabilities[0].first, "a\"b");
}

TEST(CommandJson, BadLinesNameWhatIsWrong) {
  std::string line;
  format_command(line, output(), kClasses, CommandContext{});
  auto expect_error = [](const std::string& text, const std::string& what) {
    try {
      parse_command(text);
      ADD_FAILURE() << "no error for " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect_error("{\"t\":1", "not JSON");
  expect_error("[1,2]", "not a JSON object");
  expect_error("{\"t\":1e999}", "a number out of range");  // what a network can send to `midhmi console`
  std::string no_grip = line;
  no_grip.replace(no_grip.find("\"grip_force\""), 12, "\"grip_farce\"");
  expect_error(no_grip, "'grip_force'");
  std::string bad_valid = line;
  bad_valid.replace(bad_valid.find("\"valid\":true"), 12, "\"valid\":1234");
  expect_error(bad_valid, "'valid'");
  std::string short_vector = line;
  short_vector.replace(short_vector.find("[0.42,0.1,0.3]"), 14, "[0.42,0.1]");
  expect_error(short_vector, "'robot_position'");
}

}  // namespace
}  // namespace midhmi::online
