// ROS 2's names on DDS (rt/ topics, pkg::msg::dds_::Name_ types), its
// namespace rules and its reading of ROS_DOMAIN_ID.
#include "midhmi/online/ros2_names.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include "midhmi/core/error.hpp"

namespace midhmi::online {
namespace {

TEST(Ros2Names, TopicsAndTypesAreNamedAsRmwCycloneddsNamesThem) {
  EXPECT_EQ(ros2_topic_name("/midhmi", "target_pose"), "/midhmi/target_pose");
  EXPECT_EQ(ros2_topic_name("/", "target_pose"), "/target_pose");
  EXPECT_EQ(ros2_topic_name("/robot1/hmi", "valid"), "/robot1/hmi/valid");
  EXPECT_EQ(ros2_dds_topic_name("/midhmi/target_pose"), "rt/midhmi/target_pose");
  EXPECT_EQ(ros2_dds_type_name("geometry_msgs/msg/PoseStamped"), "geometry_msgs::msg::dds_::PoseStamped_");
  EXPECT_EQ(ros2_dds_type_name("std_msgs/msg/Float32MultiArray"), "std_msgs::msg::dds_::Float32MultiArray_");
  EXPECT_THROW(ros2_dds_type_name("PoseStamped"), ConfigError);
}

TEST(Ros2Names, NamespacesFollowRos2Rules) {
  for (const char* good : {"/", "/midhmi", "/robot_1/hmi", "/_private"}) EXPECT_NO_THROW(ros2_check_namespace(good)) << good;
  const std::pair<const char*, const char*> bad[] = {
      {"", "must start with '/'"},       {"midhmi", "must start with '/'"},  {"/midhmi/", "must not end with '/'"},
      {"/a//b", "empty segment"},        {"/1robot", "starts with a digit"}, {"/mid-hmi", "the character '-'"},
      {"/mid hmi", "the character ' '"},
  };
  for (const auto& [ns, why] : bad) {
    try {
      ros2_check_namespace(ns);
      ADD_FAILURE() << "accepted '" << ns << "'";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("ROS 2 namespace '") + ns + "': "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  }
}

TEST(Ros2Names, DomainIdsAreReadAsRclReadsRosDomainId) {
  EXPECT_EQ(ros2_parse_domain("0", "ROS_DOMAIN_ID"), 0);
  EXPECT_EQ(ros2_parse_domain("42", "ROS_DOMAIN_ID"), 42);
  EXPECT_EQ(ros2_parse_domain("0x10", "ROS_DOMAIN_ID"), 16);  // strtoul base 0, as rcl
  EXPECT_EQ(ros2_parse_domain("232", "ROS_DOMAIN_ID"), 232);
  const std::pair<const char*, const char*> bad[] = {
      {"abc", "ROS_DOMAIN_ID 'abc': not an integral number"},
      {"12abc", "ROS_DOMAIN_ID '12abc': not an integral number"},
      {"233", "ROS_DOMAIN_ID '233': out of range (the RTPS ports allow domain ids 0..232; ROS 2 recommends 0..101)"},
      {"-1", "ROS_DOMAIN_ID '-1': not a domain id (0..232)"},
      {"99999999999999999999999", "ROS_DOMAIN_ID '99999999999999999999999': out of range"},
  };
  for (const auto& [text, message] : bad) {
    try {
      ros2_parse_domain(text, "ROS_DOMAIN_ID");
      ADD_FAILURE() << "accepted '" << text << "'";
    } catch (const ConfigError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(message, 0), 0u) << e.what();
    }
  }
  ::unsetenv("ROS_DOMAIN_ID");
  EXPECT_EQ(ros2_domain_from_environment(), 0);
  ::setenv("ROS_DOMAIN_ID", "", 1);
  EXPECT_EQ(ros2_domain_from_environment(), 0);  // empty: the default, as rcl
  ::setenv("ROS_DOMAIN_ID", "7", 1);
  EXPECT_EQ(ros2_domain_from_environment(), 7);
  ::setenv("ROS_DOMAIN_ID", "seven", 1);
  EXPECT_THROW(ros2_domain_from_environment(), ConfigError);
  ::unsetenv("ROS_DOMAIN_ID");
}

}  // namespace
}  // namespace midhmi::online
