// online::Ros2Publisher in-process, on a loopback-only Cyclone domain: what
// a DDS subscriber receives, the QoS and type hashes its endpoints announce,
// the robot_pose subscription, and the errors.
#include "midhmi/online/ros2_publisher.hpp"

#include <gtest/gtest.h>

#include "midhmi/core/error.hpp"
#include "midhmi_test.hpp"

#if MIDHMI_TEST_CYCLONE
#include <cstdlib>
#include <map>

#include "midhmi/online/ros2_names.hpp"
#include "midhmi/online/ros2_sink.hpp"
#include "midhmi/online/ros2_standard_types.hpp"
#include "ros2_test_dds.hpp"
#include "thrown_message.hpp"

namespace midhmi::online {
namespace {

const std::vector<std::string> kClasses{"Re", "CG", "SG"};

DecoderOutput known_output() {
  DecoderOutput o;
  o.t = 12.5;
  o.window = 40;
  o.valid = true;
  o.probabilities = Eigen::Vector3f(0.125f, 0.75f, 0.125f);
  o.predicted = 1;
  o.gesture = 1;
  o.grip_force = 7.25;
  o.pose_valid = true;
  o.hand_position = Eigen::Vector3d(0.1, 0.2, 0.3);
  o.hand_orientation = Quatd::from_wxyz(0.5, 0.5, -0.5, 0.5);
  o.robot_position = Eigen::Vector3d(1.5, -2.5, 0.75);
  o.robot_orientation = Quatd::from_wxyz(0.0, 1.0, 0.0, 0.0);
  return o;
}

class Ros2PublisherTest : public ::testing::Test {
 protected:
  void SetUp() override {
    test::write_file(dir_ / "cyclone.xml", test::loopback_cyclone_config());
    ::setenv("CYCLONEDDS_URI", ("file://" + (dir_ / "cyclone.xml").string()).c_str(), 1);
    ::unsetenv("ROS_DOMAIN_ID");
  }
  void TearDown() override { ::unsetenv("CYCLONEDDS_URI"); }
  Ros2Options options(const std::string& ns = "/midhmi") const {
    Ros2Options o;
    o.ns = ns;
    o.frame_id = "world";
    o.domain = test::test_domain();
    return o;
  }
  test::TempDir dir_{"ros2-publisher"};
};

std::string topic(const std::string& ns, const char* name) { return ros2_dds_topic_name(ros2_topic_name(ns, name)); }

TEST_F(Ros2PublisherTest, ASubscriberReceivesEveryTopicWithTheDecodersValues) {
  ASSERT_TRUE(ros2_available());
  Ros2Publisher publisher(options());
  EXPECT_EQ(publisher.domain(), test::test_domain());
  test::TestParticipant sub(publisher.domain());
  const dds_entity_t target = sub.reader(geometry_msgs_msg_dds__PoseStamped__desc, topic("/midhmi", "target_pose"));
  const dds_entity_t hand = sub.reader(geometry_msgs_msg_dds__PoseStamped__desc, topic("/midhmi", "hand_pose"));
  const dds_entity_t grip = sub.reader(std_msgs_msg_dds__Float64__desc, topic("/midhmi", "grip_force"));
  const dds_entity_t gesture = sub.reader(std_msgs_msg_dds__String__desc, topic("/midhmi", "gesture"));
  const dds_entity_t probabilities = sub.reader(std_msgs_msg_dds__Float32MultiArray__desc, topic("/midhmi", "gesture_probabilities"));
  const dds_entity_t valid = sub.reader(std_msgs_msg_dds__Bool__desc, topic("/midhmi", "valid"));
  for (dds_entity_t r : {target, hand, grip, gesture, probabilities, valid})
    ASSERT_TRUE(test::wait_until([&] { return test::matched(r) == 1; }, 5));

  const auto before = std::chrono::system_clock::now();
  DecoderOutput out = known_output();
  publisher.publish(out, kClasses);
  out.valid = false;
  out.gesture = 2;
  out.grip_force = 0;
  publisher.publish(out, kClasses);
  const auto after = std::chrono::system_clock::now();
  EXPECT_EQ(publisher.counters().outputs, 2);
  EXPECT_EQ(publisher.counters().failed_writes, 0);

  const auto& known = ros2_standard_types();
  auto values = [&](dds_entity_t reader, const char* type) {
    std::vector<std::vector<std::string>> all;
    for (const auto& bytes : test::take_serialized(reader)) all.push_back(test::read_cdr(bytes, type, known));
    return all;
  };
  const auto targets = values(target, "geometry_msgs/msg/PoseStamped");
  ASSERT_EQ(targets.size(), 2u);
  // The stamp is the host's clock at publishing (seconds since the epoch).
  const long sec = std::stol(targets[0][0].substr(std::string("header.stamp.sec=").size()));
  EXPECT_GE(sec, std::chrono::duration_cast<std::chrono::seconds>(before.time_since_epoch()).count());
  EXPECT_LE(sec, std::chrono::duration_cast<std::chrono::seconds>(after.time_since_epoch()).count());
  EXPECT_EQ(
      std::vector<std::string>(targets[0].begin() + 2, targets[0].end()),
      (std::vector<std::string>{"header.frame_id=world", "pose.position.x=1.5", "pose.position.y=-2.5", "pose.position.z=0.75",
                                "pose.orientation.x=1", "pose.orientation.y=0", "pose.orientation.z=0", "pose.orientation.w=0"}));
  const auto hands = values(hand, "geometry_msgs/msg/PoseStamped");
  ASSERT_EQ(hands.size(), 2u);
  EXPECT_EQ(hands[0][0], targets[0][0]);  // one stamp for one output
  EXPECT_EQ(
      std::vector<std::string>(hands[0].begin() + 2, hands[0].end()),
      (std::vector<std::string>{"header.frame_id=world", "pose.position.x=0.10000000000000001", "pose.position.y=0.20000000000000001",
                                "pose.position.z=0.29999999999999999", "pose.orientation.x=0.5", "pose.orientation.y=-0.5",
                                "pose.orientation.z=0.5", "pose.orientation.w=0.5"}));
  EXPECT_EQ(values(grip, "std_msgs/msg/Float64"), (std::vector<std::vector<std::string>>{{"data=7.25"}, {"data=0"}}));
  EXPECT_EQ(values(gesture, "std_msgs/msg/String"), (std::vector<std::vector<std::string>>{{"data=CG"}, {"data=SG"}}));
  const auto p = values(probabilities, "std_msgs/msg/Float32MultiArray");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0], (std::vector<std::string>{"layout.dim.size=1", "layout.dim[0].label=Re,CG,SG", "layout.dim[0].size=3",
                                            "layout.dim[0].stride=3", "layout.data_offset=0", "data.size=3", "data[0]=0.125",
                                            "data[1]=0.75", "data[2]=0.125"}));
  EXPECT_EQ(values(valid, "std_msgs/msg/Bool"), (std::vector<std::vector<std::string>>{{"data=true"}, {"data=false"}}));
}

TEST_F(Ros2PublisherTest, EndpointsAnnounceRos2sQosAndTypeHashes) {
  Ros2Publisher publisher(options("/hmi"));
  test::TestParticipant sub(publisher.domain());
  const dds_entity_t publications = dds_create_reader(sub.handle(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  const dds_entity_t subscriptions = dds_create_reader(sub.handle(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr);
  const auto& types = ros2_standard_types();
  const std::map<std::string, std::string> expected_writers{{"rt/hmi/target_pose", "geometry_msgs/msg/PoseStamped"},
                                                            {"rt/hmi/hand_pose", "geometry_msgs/msg/PoseStamped"},
                                                            {"rt/hmi/grip_force", "std_msgs/msg/Float64"},
                                                            {"rt/hmi/gesture", "std_msgs/msg/String"},
                                                            {"rt/hmi/gesture_probabilities", "std_msgs/msg/Float32MultiArray"},
                                                            {"rt/hmi/valid", "std_msgs/msg/Bool"}};
  std::map<std::string, const dds_builtintopic_endpoint_t*> seen;
  void* samples[64] = {};
  dds_sample_info_t infos[64];
  int n = 0;
  ASSERT_TRUE(test::wait_until(
      [&] {
        if (n > 0) dds_return_loan(publications, samples, n);
        n = dds_read(publications, samples, infos, 64, 64);
        seen.clear();
        for (int i = 0; i < n; ++i) {
          const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
          if (expected_writers.count(e->topic_name)) seen[e->topic_name] = e;
        }
        return seen.size() == expected_writers.size();
      },
      5));
  for (const auto& [name, ros_type] : expected_writers) {
    const dds_builtintopic_endpoint_t* e = seen.at(name);
    EXPECT_STREQ(e->type_name, ros2_dds_type_name(ros_type).c_str()) << name;
    void* user_data = nullptr;
    size_t size = 0;
    ASSERT_TRUE(dds_qget_userdata(e->qos, &user_data, &size)) << name;
    EXPECT_EQ(std::string(static_cast<const char*>(user_data), size), ros2_type_hash_user_data(ros_type, types)) << name;
    dds_free(user_data);
    dds_reliability_kind_t reliability;
    dds_duration_t blocking;
    ASSERT_TRUE(dds_qget_reliability(e->qos, &reliability, &blocking));
    EXPECT_EQ(reliability, DDS_RELIABILITY_RELIABLE) << name;
    dds_durability_kind_t durability;
    ASSERT_TRUE(dds_qget_durability(e->qos, &durability));
    EXPECT_EQ(durability, DDS_DURABILITY_VOLATILE) << name;
    dds_history_kind_t history;
    int32_t depth;
    ASSERT_TRUE(dds_qget_history(e->qos, &history, &depth));
    EXPECT_EQ(history, DDS_HISTORY_KEEP_LAST) << name;
    EXPECT_EQ(depth, 10) << name;
  }
  dds_return_loan(publications, samples, n);
  // The robot_pose reader: best effort (it matches reliable and best-effort robots), the PoseStamped hash.
  n = 0;
  const dds_builtintopic_endpoint_t* reader = nullptr;
  ASSERT_TRUE(test::wait_until(
      [&] {
        if (n > 0) dds_return_loan(subscriptions, samples, n);
        n = dds_read(subscriptions, samples, infos, 64, 64);
        for (int i = 0; i < n; ++i)
          if (std::string(static_cast<const dds_builtintopic_endpoint_t*>(samples[i])->topic_name) == "rt/hmi/robot_pose")
            reader = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
        return reader != nullptr;
      },
      5));
  EXPECT_STREQ(reader->type_name, "geometry_msgs::msg::dds_::PoseStamped_");
  void* user_data = nullptr;
  size_t size = 0;
  ASSERT_TRUE(dds_qget_userdata(reader->qos, &user_data, &size));
  EXPECT_EQ(std::string(static_cast<const char*>(user_data), size),
            "typehash=RIHS01_10f3786d7d40fd2b54367835614bff85d4ad3b5dab62bf8bca0cc232d73b4cd8;");
  dds_free(user_data);
  dds_reliability_kind_t reliability;
  dds_duration_t blocking;
  ASSERT_TRUE(dds_qget_reliability(reader->qos, &reliability, &blocking));
  EXPECT_EQ(reliability, DDS_RELIABILITY_BEST_EFFORT);
  dds_return_loan(subscriptions, samples, n);
}

geometry_msgs_msg_dds__PoseStamped_ pose_message(const char* frame, double x, double y, double z, double qx, double qy, double qz,
                                                 double qw) {
  geometry_msgs_msg_dds__PoseStamped_ m{};
  m.header.stamp = {1700000000, 500000000};
  m.header.frame_id = const_cast<char*>(frame);
  m.pose.position = {x, y, z};
  m.pose.orientation = {qx, qy, qz, qw};
  return m;
}

TEST_F(Ros2PublisherTest, RobotPosesAreTakenCheckedAndTheNewestWins) {
  Ros2Publisher publisher(options());
  test::TestParticipant robot(publisher.domain());
  const dds_entity_t writer = robot.writer(geometry_msgs_msg_dds__PoseStamped__desc, topic("/midhmi", "robot_pose"));
  ASSERT_TRUE(test::wait_until([&] { return test::matched(writer) == 1; }, 5));
  EXPECT_FALSE(publisher.take_robot_pose());

  const auto first = pose_message("world", 0.4, 0.0, 0.2, 0, 0, 0, 1);
  const auto newest = pose_message("", 0.5, -0.1, 0.3, 0, 0, 0.6, 0.8);  // an empty frame is taken as ours
  ASSERT_GE(dds_write(writer, &first), 0);
  ASSERT_GE(dds_write(writer, &newest), 0);
  std::optional<RobotPose> pose;
  ASSERT_TRUE(test::wait_until([&] { return (pose = publisher.take_robot_pose()).has_value(); }, 5));
  EXPECT_EQ(pose->position, Eigen::Vector3d(0.5, -0.1, 0.3));
  EXPECT_TRUE(test::same_rotation(pose->orientation, Quatd::from_wxyz(0.8, 0, 0, 0.6), 1e-12));
  EXPECT_DOUBLE_EQ(pose->stamp_s, 1700000000.5);
  EXPECT_FALSE(publisher.take_robot_pose());  // taken

  long rejected = 0;
  for (const auto& bad : {pose_message("base_link", 1, 2, 3, 0, 0, 0, 1), pose_message("world", NAN, 0, 0, 0, 0, 0, 1),
                          pose_message("world", 0, 0, 0, 0, 0, 0, 0), pose_message("world", 0, 0, 0, 0, 0, 0, 2)}) {
    ASSERT_GE(dds_write(writer, &bad), 0);
    ++rejected;
    ASSERT_TRUE(test::wait_until([&] { return !publisher.take_robot_pose() && publisher.counters().rejected_poses == rejected; }, 5));
  }
  EXPECT_EQ(publisher.counters().robot_poses, 1);  // keep-last 1: the first of the two good ones was overwritten
  std::string warnings;
  for (const auto& w : publisher.take_warnings()) warnings += w + "\n";
  EXPECT_NE(warnings.find("robot pose refused: frame 'base_link' on rt/midhmi/robot_pose, expected 'world'"), std::string::npos)
      << warnings;
  EXPECT_NE(warnings.find("robot pose refused: position not finite"), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("(x, y, z, w) = (0.000000, 0.000000, 0.000000, 0.000000) is not a unit quaternion"), std::string::npos)
      << warnings;
  EXPECT_NE(warnings.find("(0.000000, 0.000000, 0.000000, 2.000000) is not a unit quaternion"), std::string::npos) << warnings;
}

TEST_F(Ros2PublisherTest, AnotherWriterOnTheseTopicsOrAWrongRobotPoseTypeIsReported) {
  Ros2Publisher publisher(options());
  test::TestParticipant other(publisher.domain());
  // A second midhmi elsewhere would publish target_pose too; a robot with another Pose type on robot_pose.
  other.writer(geometry_msgs_msg_dds__PoseStamped__desc, topic("/midhmi", "target_pose"));
  other.writer(geometry_msgs_msg_dds__Pose__desc, topic("/midhmi", "robot_pose"));
  std::string warnings;
  ASSERT_TRUE(test::wait_until(
      [&] {
        for (const auto& w : publisher.take_warnings()) warnings += w + "\n";
        return warnings.find("also publishes") != std::string::npos && warnings.find("has type") != std::string::npos;
      },
      5))
      << warnings;
  EXPECT_NE(warnings.find(", type geometry_msgs::msg::dds_::PoseStamped_) also publishes rt/midhmi/target_pose on domain " +
                          std::to_string(publisher.domain())),
            std::string::npos)
      << warnings;
  EXPECT_NE(
      warnings.find("on rt/midhmi/robot_pose has type geometry_msgs::msg::dds_::Pose_, not geometry_msgs::msg::dds_::PoseStamped_"),
      std::string::npos)
      << warnings;
  EXPECT_TRUE(publisher.take_warnings().empty());  // each writer once
}

TEST_F(Ros2PublisherTest, BadConfigurationsDomainsAndASecondPublisherAreClearErrors) {
  auto error = [&](const Ros2Options& o) -> std::string {
    try {
      Ros2Publisher p(o);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "(no error)";
  };
  Ros2Options o = options();
  o.cyclone_config = "<CycloneDDS><Domain><General><Bogus>1</Bogus></General></Domain></CycloneDDS>";
  EXPECT_EQ(error(o).rfind("ROS 2: Cyclone DDS could not create DDS domain " + std::to_string(*o.domain) +
                               " with the configuration given ('<CycloneDDS>",
                           0),
            0u)
      << error(o);
  EXPECT_NE(error(o).find("//CycloneDDS/Domain/General: Bogus: unknown element"), std::string::npos) << error(o);

  ::setenv("CYCLONEDDS_URI", ("file://" + (dir_ / "missing.xml").string()).c_str(), 1);
  const std::string missing = error(options());
  EXPECT_NE(missing.find("with CYCLONEDDS_URI ('file://" + (dir_ / "missing.xml").string() + "')"), std::string::npos) << missing;
  EXPECT_NE(missing.find("can't open configuration file"), std::string::npos) << missing;
  SetUp();

  o = options();
  o.domain = 233;
  EXPECT_EQ(error(o), "ROS 2: domain id 233 is out of range (0..232; ROS 2 recommends 0..101)");
  o.domain.reset();
  ::setenv("ROS_DOMAIN_ID", "robot", 1);
  EXPECT_EQ(error(o), "ROS_DOMAIN_ID 'robot': not an integral number");
  ::unsetenv("ROS_DOMAIN_ID");
  EXPECT_EQ(error(options("midhmi")), "ROS 2 namespace 'midhmi': must start with '/' (e.g. /midhmi)");

  Ros2Publisher first(options());
  EXPECT_EQ(error(options()), "ROS 2: this process already publishes the namespace /midhmi on DDS domain " +
                                  std::to_string(test::test_domain()) + "; a second publisher would send every message twice");
  Ros2Publisher elsewhere(options("/other"));  // another namespace on the same domain is fine
  EXPECT_EQ(elsewhere.ros_namespace(), "/other");
  o = options("/third");
  o.cyclone_config = test::loopback_cyclone_config();
  EXPECT_EQ(error(o), "ROS 2: DDS domain " + std::to_string(test::test_domain()) +
                          " is already open in this process with another Cyclone DDS configuration");
}

TEST_F(Ros2PublisherTest, AnOutputThatCannotStartStandsAsideOnlyWhenOthersCarryTheCommands) {
  Decoder d = Decoder::from_file((test::fixtures_dir() / "model_small.safetensors").string());
  Session session(d);
  Ros2Options bad = options();
  bad.domain = 233;
  // Beside other sinks: no topics, the reason kept, no summary fields.
  const Ros2Output aside(session, bad, true);
  EXPECT_FALSE(aside.running());
  EXPECT_EQ(aside.not_started(), "ROS 2: domain id 233 is out of range (0..232; ROS 2 recommends 0..101)");
  EXPECT_TRUE(aside.summary_fields().empty());
  // Options that cannot be made (a domain id given as text) stand aside the same way.
  const Ros2Output unparsed(session, [] {
    Ros2Options o;
    o.domain = ros2_parse_domain("999", "--ros2-domain");
    return o;
  }, true);
  EXPECT_FALSE(unparsed.running());
  EXPECT_EQ(unparsed.not_started().rfind("--ros2-domain '999': out of range", 0), 0u) << unparsed.not_started();
  // Alone: the error stands.
  EXPECT_EQ(test::thrown_message<ConfigError>([&] { Ros2Output alone(session, bad, false); }),
            "ROS 2: domain id 233 is out of range (0..232; ROS 2 recommends 0..101)");
  // Started: its counters are the summary's ros2_ fields.
  const Ros2Output running(session, options(), false);
  EXPECT_TRUE(running.running());
  EXPECT_TRUE(running.not_started().empty());
  EXPECT_EQ(running.summary_fields(), ros2_summary_fields(Ros2Counters{}));
}

TEST_F(Ros2PublisherTest, ADomainAlreadyCreatedByOtherCodeIsJoinedWithAWarning) {
  test::TestParticipant existing(test::test_domain());  // creates the domain with its own configuration
  Ros2Publisher publisher(options());
  const auto warnings = publisher.take_warnings();
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], "ROS 2: DDS domain " + std::to_string(test::test_domain()) +
                             " was already created in this process by other code; its Cyclone DDS configuration is used, not "
                             "CYCLONEDDS_URI ('file://" +
                             (dir_ / "cyclone.xml").string() + "')");
  const dds_entity_t reader = existing.reader(std_msgs_msg_dds__Bool__desc, "rt/midhmi/valid");
  ASSERT_TRUE(test::wait_until([&] { return test::matched(reader) == 1; }, 5));
  publisher.publish(known_output(), kClasses);
  EXPECT_EQ(test::take_serialized(reader).size(), 1u);
}

}  // namespace
}  // namespace midhmi::online

#else  // a build without Cyclone DDS

namespace midhmi::online {
namespace {

TEST(Ros2PublisherTest, WithoutCycloneDdsTheSinkSaysItWasNotBuilt) {
  EXPECT_FALSE(ros2_available());
  std::string message =
      test::thrown_message<ConfigError>([&] { Ros2Publisher p; });
  EXPECT_NE(message.find("ROS 2 support was not built"), std::string::npos)
      << message;
  GTEST_SKIP() << "Cyclone DDS was not found when midhmi was configured: the DDS tests of test_ros2 are not built";
}

}  // namespace
}  // namespace midhmi::online
#endif
