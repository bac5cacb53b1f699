// `midhmi serve --ros2` decoding a session that `midhmi replay` sends, on
// the loopback only: a DDS subscriber in this process receives every topic,
// and each message equals the JSON-lines command of the same window; a robot
// pose sent here moves the next target; problems at start are reported and
// the JSON lines go on.
#if MIDHMI_TEST_CYCLONE
#include <gtest/gtest.h>

#include <cstdlib>
#include <iomanip>
#include <sstream>
#include <thread>

#include "cli_loopback.hpp"
#include "midhmi/io/recording_file.hpp"
#include "midhmi/online/ros2_names.hpp"
#include "midhmi/online/ros2_standard_types.hpp"
#include "ros2_test_dds.hpp"

namespace midhmi {
namespace {

using nlohmann::json;

std::string topic(const char* name) { return online::ros2_dds_topic_name(online::ros2_topic_name("/midhmi", name)); }

// As the test's CDR reader writes values.
std::string d17(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}
std::string f9(float v) {
  std::ostringstream s;
  s << std::setprecision(9) << v;
  return s.str();
}

class Ros2Serve : public ::testing::Test {
 protected:
  void SetUp() override {
    // serve reads its Cyclone configuration from CYCLONEDDS_URI (loopback only, with a
    // config trace to check that), its domain from ROS_DOMAIN_ID; this process opens its
    // own domain with the same restrictions.
    test::write_file(dir_ / "serve-cyclone.xml", test::loopback_cyclone_config((dir_ / "serve-trace.txt").string()));
    ::setenv("CYCLONEDDS_URI", ("file://" + (dir_ / "serve-cyclone.xml").string()).c_str(), 1);
    ::setenv("ROS_DOMAIN_ID", std::to_string(test::test_domain()).c_str(), 1);
  }
  void TearDown() override {
    ::unsetenv("CYCLONEDDS_URI");
    ::unsetenv("ROS_DOMAIN_ID");
  }
  test::TempDir dir_{"ros2-serve"};
};

TEST_F(Ros2Serve, EveryDdsMessageEqualsTheJsonLineOfItsWindow) {
  io::write_recording(dir_ / "r.h5", test::loopback_session());
  test::TestParticipant sub(test::test_domain());
  const dds_entity_t target = sub.reader(geometry_msgs_msg_dds__PoseStamped__desc, topic("target_pose"));
  const dds_entity_t hand = sub.reader(geometry_msgs_msg_dds__PoseStamped__desc, topic("hand_pose"));
  const dds_entity_t grip = sub.reader(std_msgs_msg_dds__Float64__desc, topic("grip_force"));
  const dds_entity_t gesture = sub.reader(std_msgs_msg_dds__String__desc, topic("gesture"));
  const dds_entity_t probabilities = sub.reader(std_msgs_msg_dds__Float32MultiArray__desc, topic("gesture_probabilities"));
  const dds_entity_t valid = sub.reader(std_msgs_msg_dds__Bool__desc, topic("valid"));
  bool all_matched = false;
  // Nothing is sent before every reader has found serve's writer: a volatile topic keeps nothing for latecomers.
  const test::Loopback run = test::run_loopback(dir_ / "r.h5", dir_, "", {"--ros2"}, [&] {
    all_matched = test::wait_until(
        [&] {
          for (dds_entity_t r : {target, hand, grip, gesture, probabilities, valid})
            if (test::matched(r) != 1) return false;
          return true;
        },
        20);
  });
  ASSERT_TRUE(all_matched) << test::read_file(dir_ / "serve.err");
  ASSERT_EQ(run.replay.exit_code, 0) << run.replay.err;
  ASSERT_EQ(run.serve_exit, 0) << run.serve_err;
  const std::vector<json>& commands = run.commands;
  ASSERT_GT(commands.size(), 600u);
  EXPECT_EQ(test::summary_field(run.serve_err, "ros2_outputs"), double(commands.size()));
  EXPECT_EQ(test::summary_field(run.serve_err, "ros2_failed_writes"), 0);

  const auto& known = online::ros2_standard_types();
  auto values = [&](dds_entity_t reader, const char* type) {
    std::vector<std::vector<std::string>> all;
    for (const auto& bytes : test::take_serialized(reader)) all.push_back(test::read_cdr(bytes, type, known));
    return all;
  };
  const auto targets = values(target, "geometry_msgs/msg/PoseStamped");
  const auto hands = values(hand, "geometry_msgs/msg/PoseStamped");
  const auto grips = values(grip, "std_msgs/msg/Float64");
  const auto gestures = values(gesture, "std_msgs/msg/String");
  const auto probs = values(probabilities, "std_msgs/msg/Float32MultiArray");
  const auto valids = values(valid, "std_msgs/msg/Bool");
  for (const auto* v : {&targets, &hands, &grips, &gestures, &probs, &valids}) ASSERT_EQ(v->size(), commands.size());

  auto pose = [](const json& p, const json& q) {  // JSON quaternions are (w, x, y, z); ROS's are (x, y, z, w)
    return std::vector<std::string>{"header.frame_id=world",
                                    "pose.position.x=" + d17(p[0].get<double>()),
                                    "pose.position.y=" + d17(p[1].get<double>()),
                                    "pose.position.z=" + d17(p[2].get<double>()),
                                    "pose.orientation.x=" + d17(q[1].get<double>()),
                                    "pose.orientation.y=" + d17(q[2].get<double>()),
                                    "pose.orientation.z=" + d17(q[3].get<double>()),
                                    "pose.orientation.w=" + d17(q[0].get<double>())};
  };
  const char* classes[] = {"Re", "CG", "SG", "LG", "HG", "PP", "TP", "LP"};
  std::string last_stamp;
  std::size_t valid_count = 0;
  for (std::size_t i = 0; i < commands.size(); ++i) {
    const json& c = commands[i];
    ASSERT_EQ(std::vector<std::string>(targets[i].begin() + 2, targets[i].end()), pose(c["robot_position"], c["robot_orientation"]))
        << "window " << i;
    ASSERT_EQ(std::vector<std::string>(hands[i].begin() + 2, hands[i].end()), pose(c["hand_position"], c["hand_orientation"]))
        << "window " << i;
    const std::string stamp = targets[i][0] + " " + targets[i][1];
    ASSERT_EQ(hands[i][0] + " " + hands[i][1], stamp);
    ASSERT_EQ(grips[i], std::vector<std::string>{"data=" + d17(c["grip_force"].get<double>())}) << "window " << i;
    ASSERT_EQ(gestures[i], std::vector<std::string>{"data=" + c["gesture"].get<std::string>()}) << "window " << i;
    std::vector<std::string> p{"layout.dim.size=1",    "layout.dim[0].label=Re,CG,SG,LG,HG,PP,TP,LP",
                               "layout.dim[0].size=8", "layout.dim[0].stride=8",
                               "layout.data_offset=0", "data.size=8"};
    for (int k = 0; k < 8; ++k)
      p.push_back("data[" + std::to_string(k) + "]=" + f9(float(c["probabilities"][classes[k]].get<double>())));
    ASSERT_EQ(probs[i], p) << "window " << i;
    ASSERT_EQ(valids[i], std::vector<std::string>{std::string("data=") + (c["valid"].get<bool>() ? "true" : "false")})
        << "window " << i;
    valid_count += c["valid"].get<bool>();
    last_stamp = stamp;
  }
  EXPECT_GT(valid_count, commands.size() / 2);  // the comparison covers valid commands, not holds alone

  // serve's Cyclone used the loopback interface alone, without multicast, and only 127.0.0.1 as peer.
  const std::string trace = test::read_file(dir_ / "serve-trace.txt");
  const auto selected = trace.find("selected interfaces: ");
  ASSERT_NE(selected, std::string::npos) << trace.substr(0, 2000);
  const std::string interfaces = trace.substr(selected, trace.find('\n', selected) - selected);
  EXPECT_EQ(interfaces.rfind("selected interfaces: lo (", 0), 0u) << interfaces;
  EXPECT_EQ(interfaces.find("),"), std::string::npos) << interfaces;  // one interface
  EXPECT_NE(trace.find("Domain/General/AllowMulticast/#text: false"), std::string::npos);
  std::istringstream lines(trace);
  std::size_t peer_lines = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.find("add_peer_addresses: add") == std::string::npos) continue;
    ++peer_lines;
    std::istringstream words(line.substr(line.find("add_peer_addresses: add") + 23));
    for (std::string w; words >> w;) {
      if (w.rfind("udp/", 0) == 0) {
        EXPECT_EQ(w.rfind("udp/127.0.0.1:", 0), 0u) << line;
      }
    }
  }
  EXPECT_GT(peer_lines, 0u);
}

TEST_F(Ros2Serve, ARobotPoseMovesTheNextTargetAsSetRobotPoseDoes) {
  io::write_recording(dir_ / "r.h5", test::loopback_session());
  test::TestParticipant robot(test::test_domain());
  const dds_entity_t writer = robot.writer(geometry_msgs_msg_dds__PoseStamped__desc, topic("robot_pose"));
  const Eigen::Vector3d measured(10.0, -20.0, 5.0);  // far from anything the hand moves the target to
  std::thread sender;
  bool matched = false;
  const test::Loopback run = test::run_loopback(dir_ / "r.h5", dir_, "--speed 1", {"--ros2"}, [&] {
    matched = test::wait_until([&] { return test::matched(writer) == 1; }, 20);
    sender = std::thread([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // mid-session, at real-time speed
      geometry_msgs_msg_dds__PoseStamped_ m{};
      m.header.frame_id = const_cast<char*>("world");
      m.pose.position = {measured.x(), measured.y(), measured.z()};
      m.pose.orientation = {0.0, 0.0, 0.0, 1.0};
      EXPECT_GE(dds_write(writer, &m), 0);
    });
  });
  if (sender.joinable()) sender.join();
  ASSERT_TRUE(matched) << test::read_file(dir_ / "serve.err");
  ASSERT_EQ(run.serve_exit, 0) << run.serve_err;
  EXPECT_EQ(test::summary_field(run.serve_err, "ros2_robot_poses"), 1);
  const std::vector<json>& c = run.commands;
  ASSERT_GT(c.size(), 600u);
  // The target moves by delta_p each step from where it was, except at the one
  // command after the robot's pose arrived: there it is that pose plus delta_p.
  auto vec = [](const json& j) { return Eigen::Vector3d(j[0].get<double>(), j[1].get<double>(), j[2].get<double>()); };
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  std::vector<std::size_t> jumps;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Eigen::Vector3d robot = vec(c[i]["robot_position"]), delta = vec(c[i]["delta_p"]);
    if ((robot - (previous + delta)).norm() > 1e-9) jumps.push_back(i);
    previous = robot;
  }
  ASSERT_EQ(jumps.size(), 1u);
  const std::size_t k = jumps[0];
  EXPECT_LT((vec(c[k]["robot_position"]) - vec(c[k]["delta_p"]) - measured).norm(), 1e-9);
  EXPECT_GT((vec(c[k - 1]["robot_position"]) - measured).norm(), 10.0);
  EXPECT_GT(c[k]["t"].get<double>(), 1.0);  // sent 1.5 s into a real-time replay
}

TEST_F(Ros2Serve, AnotherPublisherOnTheNamespaceIsReported) {
  io::write_recording(dir_ / "r.h5", test::loopback_session(1.0));
  test::TestParticipant other(test::test_domain());
  other.writer(geometry_msgs_msg_dds__PoseStamped__desc, topic("target_pose"));  // as a second midhmi would
  const test::Loopback run = test::run_loopback(dir_ / "r.h5", dir_, "--speed 1", {"--ros2"});
  ASSERT_EQ(run.serve_exit, 0) << run.serve_err;
  EXPECT_NE(run.serve_err.find("midhmi serve: warning: ROS 2: another DDS writer ("), std::string::npos) << run.serve_err;
  EXPECT_NE(run.serve_err.find("also publishes rt/midhmi/target_pose on domain " + std::to_string(test::test_domain()) +
                               ": subscribers receive both; is a second midhmi running with this namespace?"),
            std::string::npos)
      << run.serve_err;
  EXPECT_GT(run.commands.size(), 200u);
}

TEST_F(Ros2Serve, Ros2ProblemsAtStartAreReportedAndTheJsonLinesGoOn) {
  io::write_recording(dir_ / "r.h5", test::loopback_session(0.5));
  const std::string missing = (dir_ / "missing.xml").string();
  ::setenv("CYCLONEDDS_URI", ("file://" + missing).c_str(), 1);
  test::Loopback run = test::run_loopback(dir_ / "r.h5", dir_, "", {"--ros2"});
  EXPECT_EQ(run.serve_exit, 0) << run.serve_err;
  EXPECT_NE(run.serve_err.find("midhmi serve: warning: the ROS 2 sink did not start, the JSON lines go on: ROS 2: Cyclone DDS could "
                               "not create DDS domain " +
                               std::to_string(test::test_domain()) + " with CYCLONEDDS_URI ('file://" + missing +
                               "'): can't open configuration file"),
            std::string::npos)
      << run.serve_err;
  EXPECT_GT(run.commands.size(), 50u);
  EXPECT_EQ(run.serve_err.find("ros2_outputs="), std::string::npos);  // no ROS 2 sink in the summary

  SetUp();
  run = test::run_loopback(dir_ / "r.h5", dir_, "", {"--ros2", "--ros2-domain", "999"});
  EXPECT_EQ(run.serve_exit, 0) << run.serve_err;
  EXPECT_NE(run.serve_err.find("the ROS 2 sink did not start, the JSON lines go on: --ros2-domain '999': out of range"),
            std::string::npos)
      << run.serve_err;
  EXPECT_GT(run.commands.size(), 50u);

  ::setenv("ROS_DOMAIN_ID", "robot", 1);
  run = test::run_loopback(dir_ / "r.h5", dir_, "", {"--ros2", "--ros2-namespace", "/a-b"});
  EXPECT_NE(run.serve_err.find("the ROS 2 sink did not start, the JSON lines go on: ROS 2 namespace '/a-b': has the character '-'"),
            std::string::npos)
      << run.serve_err;
  run = test::run_loopback(dir_ / "r.h5", dir_, "", {"--ros2"});
  EXPECT_NE(run.serve_err.find("the ROS 2 sink did not start, the JSON lines go on: ROS_DOMAIN_ID 'robot': not an integral number"),
            std::string::npos)
      << run.serve_err;
  EXPECT_GT(run.commands.size(), 50u);

  // With ROS 2 as the only sink, a failure is the command's failure.
  ::setenv("CYCLONEDDS_URI", ("file://" + missing).c_str(), 1);
  ::unsetenv("ROS_DOMAIN_ID");
  const std::string inputs = " --emg file://" + (dir_ / "none.bin").string() + " --hand-imu file://" + (dir_ / "none.bin").string();
  auto r = test::run_cli("serve --model " + test::small_model() + inputs + " --ros2");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("can't open configuration file"), std::string::npos) << r.err;
  r = test::run_cli("serve --model " + test::small_model() + inputs);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("give --commands URL, --ros2, or both"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace midhmi
#endif  // MIDHMI_TEST_CYCLONE
