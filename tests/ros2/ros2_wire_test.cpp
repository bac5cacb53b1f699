// The message types generated from src/online/ros2/ros2_messages.idl against
// ROS 2's: the DDS type names, the field order (the CDR bytes Cyclone writes,
// read back in the order of the hashed type descriptions), and the pinned
// bytes of known messages. In-process, on a loopback-only domain.
#if MIDHMI_TEST_CYCLONE
#include <gtest/gtest.h>

#include "midhmi/online/ros2_names.hpp"
#include "midhmi/online/ros2_standard_types.hpp"
#include "ros2_test_dds.hpp"

namespace midhmi::online {
namespace {

using test::read_cdr;
using test::take_serialized;

struct WireType {
  const char* ros_type;
  const dds_topic_descriptor_t* descriptor;
};
const WireType kWireTypes[] = {
    {"builtin_interfaces/msg/Time", &builtin_interfaces_msg_dds__Time__desc},
    {"std_msgs/msg/Header", &std_msgs_msg_dds__Header__desc},
    {"std_msgs/msg/Float64", &std_msgs_msg_dds__Float64__desc},
    {"std_msgs/msg/String", &std_msgs_msg_dds__String__desc},
    {"std_msgs/msg/Bool", &std_msgs_msg_dds__Bool__desc},
    {"std_msgs/msg/MultiArrayDimension", &std_msgs_msg_dds__MultiArrayDimension__desc},
    {"std_msgs/msg/MultiArrayLayout", &std_msgs_msg_dds__MultiArrayLayout__desc},
    {"std_msgs/msg/Float32MultiArray", &std_msgs_msg_dds__Float32MultiArray__desc},
    {"geometry_msgs/msg/Point", &geometry_msgs_msg_dds__Point__desc},
    {"geometry_msgs/msg/Quaternion", &geometry_msgs_msg_dds__Quaternion__desc},
    {"geometry_msgs/msg/Pose", &geometry_msgs_msg_dds__Pose__desc},
    {"geometry_msgs/msg/PoseStamped", &geometry_msgs_msg_dds__PoseStamped__desc},
};

TEST(Ros2Wire, EveryGeneratedTypeHasTheDdsNameOfItsRosType) {
  ASSERT_EQ(std::size(kWireTypes), ros2_standard_types().size());
  for (const auto& t : kWireTypes) {
    EXPECT_STREQ(t.descriptor->m_typename, ros2_dds_type_name(t.ros_type).c_str());
    EXPECT_EQ(t.descriptor->m_nkeys, 0u) << t.ros_type << ": ROS 2 topics are keyless";
  }
}

// Writes one sample through Cyclone on a private domain and returns its wire bytes.
class Ros2WireBytes : public ::testing::Test {
 protected:
  template <class Sample>
  std::vector<std::uint8_t> bytes(const dds_topic_descriptor_t& type, const Sample& sample) {
    const std::string topic = std::string("rt/wire/") + std::to_string(counter_++);
    const dds_entity_t reader = participant_.reader(type, topic);
    const dds_entity_t writer = participant_.writer(type, topic);
    EXPECT_GE(dds_write(writer, &sample), 0);
    std::vector<std::vector<std::uint8_t>> taken;
    EXPECT_TRUE(test::wait_until([&] { return !(taken = take_serialized(reader)).empty(); }, 5));
    return taken.empty() ? std::vector<std::uint8_t>{} : taken.front();
  }
  test::TestParticipant participant_{test::test_domain()};
  int counter_ = 0;
};

TEST_F(Ros2WireBytes, FieldsAreOnTheWireInTheOrderOfRos2sDescriptions) {
  const auto& known = ros2_standard_types();
  geometry_msgs_msg_dds__PoseStamped_ pose{};
  pose.header.stamp = {-5, 7};
  pose.header.frame_id = const_cast<char*>("world");
  pose.pose.position = {1.5, -2.25, 3.125};
  pose.pose.orientation = {0.5, -0.5, 0.25, 0.75};  // x, y, z, w: w last, as ROS 2 has it
  EXPECT_EQ(read_cdr(bytes(geometry_msgs_msg_dds__PoseStamped__desc, pose), "geometry_msgs/msg/PoseStamped", known),
            (std::vector<std::string>{"header.stamp.sec=-5", "header.stamp.nanosec=7", "header.frame_id=world", "pose.position.x=1.5",
                                      "pose.position.y=-2.25", "pose.position.z=3.125", "pose.orientation.x=0.5",
                                      "pose.orientation.y=-0.5", "pose.orientation.z=0.25", "pose.orientation.w=0.75"}));

  float data[] = {0.25f, 0.5f, 0.125f};
  std_msgs_msg_dds__MultiArrayDimension_ dim{const_cast<char*>("Re,CG,SG"), 3, 3};
  std_msgs_msg_dds__Float32MultiArray_ probabilities{};
  probabilities.layout.dim = {1, 1, &dim, false};
  probabilities.layout.data_offset = 9;
  probabilities.data = {3, 3, data, false};
  EXPECT_EQ(
      read_cdr(bytes(std_msgs_msg_dds__Float32MultiArray__desc, probabilities), "std_msgs/msg/Float32MultiArray", known),
      (std::vector<std::string>{"layout.dim.size=1", "layout.dim[0].label=Re,CG,SG", "layout.dim[0].size=3", "layout.dim[0].stride=3",
                                "layout.data_offset=9", "data.size=3", "data[0]=0.25", "data[1]=0.5", "data[2]=0.125"}));

  EXPECT_EQ(read_cdr(bytes(std_msgs_msg_dds__Float64__desc, std_msgs_msg_dds__Float64_{12.5}), "std_msgs/msg/Float64", known),
            (std::vector<std::string>{"data=12.5"}));
  EXPECT_EQ(read_cdr(bytes(std_msgs_msg_dds__String__desc, std_msgs_msg_dds__String_{const_cast<char*>("CG")}), "std_msgs/msg/String",
                     known),
            (std::vector<std::string>{"data=CG"}));
  EXPECT_EQ(read_cdr(bytes(std_msgs_msg_dds__Bool__desc, std_msgs_msg_dds__Bool_{true}), "std_msgs/msg/Bool", known),
            (std::vector<std::string>{"data=true"}));
}

// The bytes of known messages, worked out by hand from plain CDR's rules
// (little endian, each value aligned to its size from the end of the
// 4-byte encapsulation header, strings as length with NUL, then bytes).
TEST_F(Ros2WireBytes, KnownMessagesSerializeToPinnedBytes) {
  geometry_msgs_msg_dds__PoseStamped_ pose{};
  pose.header.stamp = {1, 2};
  pose.header.frame_id = const_cast<char*>("map");
  pose.pose.position = {1.0, 2.0, 3.0};
  pose.pose.orientation = {0.0, 0.0, 0.0, 1.0};
  const std::vector<std::uint8_t> pose_bytes{
      0x00, 0x01, 0x00, 0x00,                          // CDR_LE encapsulation, no options
      0x01, 0x00, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00,  // stamp.sec = 1, stamp.nanosec = 2
      0x04, 0x00, 0x00, 0x00, 'm',  'a',  'p',  0x00,  // frame_id: length 4 with the NUL, "map"; ends at 16, aligned for 8
      0,    0,    0,    0,    0,    0,    0xf0, 0x3f,  // position.x = 1.0
      0,    0,    0,    0,    0,    0,    0x00, 0x40,  // position.y = 2.0
      0,    0,    0,    0,    0,    0,    0x08, 0x40,  // position.z = 3.0
      0,    0,    0,    0,    0,    0,    0,    0,     // orientation.x = 0
      0,    0,    0,    0,    0,    0,    0,    0,     // orientation.y = 0
      0,    0,    0,    0,    0,    0,    0,    0,     // orientation.z = 0
      0,    0,    0,    0,    0,    0,    0xf0, 0x3f,  // orientation.w = 1.0
  };
  EXPECT_EQ(bytes(geometry_msgs_msg_dds__PoseStamped__desc, pose), pose_bytes);

  float data[] = {1.0f, 0.0f};
  std_msgs_msg_dds__MultiArrayDimension_ dim{const_cast<char*>("Re,CG"), 2, 2};
  std_msgs_msg_dds__Float32MultiArray_ probabilities{};
  probabilities.layout.dim = {1, 1, &dim, false};
  probabilities.data = {2, 2, data, false};
  const std::vector<std::uint8_t> probabilities_bytes{
      0x00, 0x01, 0x00, 0x00,                                     // CDR_LE
      0x01, 0x00, 0x00, 0x00,                                     // layout.dim: 1 dimension
      0x06, 0x00, 0x00, 0x00, 'R',  'e',  ',',  'C',  'G', 0x00,  // label "Re,CG"
      0x00, 0x00,                                                 // padding to 4
      0x02, 0x00, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00,             // size = 2, stride = 2
      0x00, 0x00, 0x00, 0x00,                                     // layout.data_offset = 0
      0x02, 0x00, 0x00, 0x00,                                     // data: 2 floats
      0x00, 0x00, 0x80, 0x3f, 0x00, 0x00, 0x00, 0x00,             // 1.0f, 0.0f
  };
  EXPECT_EQ(bytes(std_msgs_msg_dds__Float32MultiArray__desc, probabilities), probabilities_bytes);

  // One byte of payload: the encapsulation options count the three bytes of padding.
  EXPECT_EQ(bytes(std_msgs_msg_dds__Bool__desc, std_msgs_msg_dds__Bool_{true}),
            (std::vector<std::uint8_t>{0x00, 0x01, 0x00, 0x03, 0x01, 0x00, 0x00, 0x00}));
}

}  // namespace
}  // namespace midhmi::online
#endif  // MIDHMI_TEST_CYCLONE
