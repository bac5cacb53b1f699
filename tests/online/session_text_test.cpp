// What a session logs besides its status: the warning about links without
// a key, and the ROS 2 sink's counters in the summary line.
#include <gtest/gtest.h>

#include "midhmi/online/link_auth.hpp"
#include "midhmi/online/ros2_publisher.hpp"

namespace midhmi::online {
namespace {

TEST(UnauthenticatedLinksWarning, NamesTheLinksWithoutAKey) {
  EXPECT_EQ(unauthenticated_links_warning({}, false), "") << "every link authenticated: nothing to say";
  EXPECT_EQ(unauthenticated_links_warning({"emg", "hand_imu"}, false),
            "authentication is off for emg, hand_imu: frames from any host that reaches these links are decoded as the "
            "operator's (--key FILE; docs/protocols.md, \"Authenticated links\")");
  EXPECT_EQ(unauthenticated_links_warning({}, true),
            "authentication is off for the commands: a client cannot tell them from forged ones (--key FILE; "
            "docs/protocols.md, \"Authenticated links\")");
  const std::string both = unauthenticated_links_warning({"forearm_imu"}, true);
  EXPECT_NE(both.find("for forearm_imu: "), std::string::npos) << both;
  EXPECT_NE(both.find("; for the commands too: "), std::string::npos) << both;
}

TEST(Ros2SummaryFields, EveryCounterByName) {
  const Ros2Counters c{.outputs = 7, .failed_writes = 1, .robot_poses = 3, .rejected_poses = 2};
  const std::vector<std::pair<std::string, std::string>> want = {
      {"ros2_outputs", "7"}, {"ros2_failed_writes", "1"}, {"ros2_robot_poses", "3"}, {"ros2_rejected_poses", "2"}};
  EXPECT_EQ(ros2_summary_fields(c), want);
}

}  // namespace
}  // namespace midhmi::online
