// `midhmi serve --ros2` (Cyclone DDS) against eProsima Fast DDS, the DDS of
// ROS 2's default middleware, on the loopback only: a Fast DDS participant
// in this process, with type support written here for the ROS 2 DDS types,
// receives target_pose and gesture and publishes robot_pose. Built when
// Fast DDS is found (Debian's libfastrtps-dev: scripts/install-deps.sh --fastdds).
#if MIDHMI_TEST_CYCLONE && MIDHMI_TEST_FASTDDS
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <thread>

#include "cli_loopback.hpp"
#include "midhmi/io/recording_file.hpp"
#include "ros2_test_dds.hpp"

namespace midhmi {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastcdr::Cdr;

struct PoseStamped {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
  std::string frame_id;
  double position[3] = {};
  double orientation[4] = {0, 0, 0, 1};  // x, y, z, w
};
struct String {
  std::string data;
};

void write(Cdr& s, const PoseStamped& m) {
  s << m.sec << m.nanosec << m.frame_id;
  for (double v : m.position) s << v;
  for (double v : m.orientation) s << v;
}
void read(Cdr& s, PoseStamped& m) {
  s >> m.sec >> m.nanosec >> m.frame_id;
  for (double& v : m.position) s >> v;
  for (double& v : m.orientation) s >> v;
}
void write(Cdr& s, const String& m) { s << m.data; }
void read(Cdr& s, String& m) { s >> m.data; }

// Fast DDS type support for a ROS 2 DDS type, in plain CDR as ROS 2's middlewares write it.
template <class T>
class TypeSupport : public fdds::TopicDataType {
 public:
  explicit TypeSupport(const char* dds_name) {
    setName(dds_name);
    m_typeSize = 4096;
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload->data), payload->max_size);
    Cdr s(buffer, Cdr::DEFAULT_ENDIAN, Cdr::DDS_CDR);
    payload->encapsulation = s.endianness() == Cdr::BIG_ENDIANNESS ? CDR_BE : CDR_LE;
    s.serialize_encapsulation();
    write(s, *static_cast<const T*>(data));
    payload->length = std::uint32_t(s.getSerializedDataLength());
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload->data), payload->length);
    Cdr s(buffer, Cdr::DEFAULT_ENDIAN, Cdr::DDS_CDR);
    s.read_encapsulation();
    read(s, *static_cast<T*>(data));
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void*) override {
    return [] { return 4096u; };
  }
  void* createData() override { return new T(); }
  void deleteData(void* data) override { delete static_cast<T*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

// A Fast DDS participant on the loopback only: UDP on 127.0.0.1, unicast
// locators of its own (so no multicast), 127.0.0.1 as the initial peer.
class FastDdsParticipant {
 public:
  explicit FastDdsParticipant(int domain) {
    fdds::DomainParticipantQos q;
    q.transport().use_builtin_transports = false;
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.push_back("127.0.0.1");
    q.transport().user_transports.push_back(udp);
    constexpr int kParticipantId = 7;  // Cyclone reaches it through its peer list (indices 0..20)
    q.wire_protocol().participant_id = kParticipantId;
    auto locator = [&](int offset) {
      eprosima::fastrtps::rtps::Locator_t l;
      eprosima::fastrtps::rtps::IPLocator::setIPv4(l, "127.0.0.1");
      l.port = std::uint32_t(7400 + 250 * domain + offset + 2 * kParticipantId);
      return l;
    };
    q.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(locator(10));
    q.wire_protocol().default_unicast_locator_list.push_back(locator(11));
    eprosima::fastrtps::rtps::Locator_t peer;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, "127.0.0.1");
    q.wire_protocol().builtin.initialPeersList.push_back(peer);
    participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(fdds::DomainId_t(domain), q);
    EXPECT_NE(participant_, nullptr);
    pose_.reset(new TypeSupport<PoseStamped>("geometry_msgs::msg::dds_::PoseStamped_"));
    string_.reset(new TypeSupport<String>("std_msgs::msg::dds_::String_"));
    pose_.register_type(participant_);
    string_.register_type(participant_);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  }
  ~FastDdsParticipant() {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  fdds::DataReader* reader(const char* topic, bool pose) {
    fdds::Topic* t = participant_->create_topic(topic, (pose ? pose_ : string_).get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
    q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    q.resource_limits().max_samples = q.resource_limits().max_samples_per_instance = 100000;
    return subscriber_->create_datareader(t, q);
  }
  fdds::DataWriter* pose_writer(const char* topic) {
    fdds::Topic* t = participant_->create_topic(topic, pose_.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
    q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    return publisher_->create_datawriter(t, q);
  }

 private:
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::TypeSupport pose_, string_;
  fdds::Subscriber* subscriber_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
};

// Every sample, once none has come for half a second.
template <class T>
std::vector<T> take_all(fdds::DataReader* reader) {
  std::vector<T> out;
  T sample;
  fdds::SampleInfo info;
  for (auto quiet_since = std::chrono::steady_clock::now();
       std::chrono::steady_clock::now() - quiet_since < std::chrono::milliseconds(500);) {
    bool any = false;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) out.push_back(sample);
      any = true;
    }
    if (any) quiet_since = std::chrono::steady_clock::now();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return out;
}

TEST(Ros2FastDds, AFastDdsParticipantReceivesTheCommandsAndMovesTheTarget) {
  test::TempDir dir("ros2-fastdds");
  test::write_file(dir / "cyclone.xml", test::loopback_cyclone_config());
  ::setenv("CYCLONEDDS_URI", ("file://" + (dir / "cyclone.xml").string()).c_str(), 1);
  ::setenv("ROS_DOMAIN_ID", std::to_string(test::test_domain()).c_str(), 1);
  io::write_recording(dir / "r.h5", test::loopback_session());
  FastDdsParticipant fast(test::test_domain());
  fdds::DataReader* target = fast.reader("rt/midhmi/target_pose", true);
  fdds::DataReader* gesture = fast.reader("rt/midhmi/gesture", false);
  fdds::DataWriter* robot = fast.pose_writer("rt/midhmi/robot_pose");
  bool matched = false;
  std::thread sender;
  const test::Loopback run = test::run_loopback(dir / "r.h5", dir, "--speed 1", {"--ros2"}, [&] {
    matched = test::wait_until(
        [&] {
          fdds::SubscriptionMatchedStatus s;
          fdds::PublicationMatchedStatus p;
          target->get_subscription_matched_status(s);
          robot->get_publication_matched_status(p);
          return s.current_count == 1 && p.current_count == 1;
        },
        20);
    sender = std::thread([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(1500));
      PoseStamped m;
      m.frame_id = "world";
      m.position[0] = 10.0;
      m.position[1] = -20.0;
      m.position[2] = 5.0;
      EXPECT_TRUE(robot->write(&m));
    });
  });
  if (sender.joinable()) sender.join();
  ::unsetenv("CYCLONEDDS_URI");
  ::unsetenv("ROS_DOMAIN_ID");
  ASSERT_TRUE(matched) << test::read_file(dir / "serve.err");
  ASSERT_EQ(run.serve_exit, 0) << run.serve_err;
  EXPECT_EQ(test::summary_field(run.serve_err, "ros2_robot_poses"), 1);
  const auto& c = run.commands;
  const auto targets = take_all<PoseStamped>(target);
  const auto gestures = take_all<String>(gesture);
  // A volatile topic: what serve published before its writer had found this
  // reader (discovery takes a moment, more on a loaded machine) is not
  // received, and a writer keeps the last 10 messages for a reader that is
  // slow to acknowledge (ROS 2's default history): on a loaded machine some
  // are lost. Each message received equals a command, in the commands' order.
  ASSERT_GT(targets.size(), c.size() / 4) << c.size() << "\n" << run.serve_err;
  ASSERT_GT(gestures.size(), c.size() / 4) << c.size();
  auto same = [](const PoseStamped& m, const nlohmann::json& cmd) {
    for (int k = 0; k < 3; ++k)
      if (m.position[k] != cmd["robot_position"][k].get<double>() || m.orientation[k] != cmd["robot_orientation"][k + 1].get<double>())
        return false;
    return m.frame_id == "world" && m.orientation[3] == cmd["robot_orientation"][0].get<double>();
  };
  std::size_t next = 0;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    while (next < c.size() && !same(targets[i], c[next])) ++next;
    ASSERT_LT(next, c.size()) << "target " << i << " of " << targets.size() << " equals no later command";
    ++next;
  }
  // The gestures likewise, in order.
  next = 0;
  for (std::size_t i = 0; i < gestures.size(); ++i) {
    while (next < c.size() && gestures[i].data != c[next]["gesture"].get<std::string>()) ++next;
    ASSERT_LT(next, c.size()) << "gesture " << i << " of " << gestures.size() << " equals no later command";
    ++next;
  }
  // The pose Fast DDS sent moved the target once: to it, plus that step's delta_p.
  auto vec = [](const nlohmann::json& j) { return Eigen::Vector3d(j[0].get<double>(), j[1].get<double>(), j[2].get<double>()); };
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  std::vector<std::size_t> jumps;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if ((vec(c[i]["robot_position"]) - (previous + vec(c[i]["delta_p"]))).norm() > 1e-9) jumps.push_back(i);
    previous = vec(c[i]["robot_position"]);
  }
  ASSERT_EQ(jumps.size(), 1u);
  EXPECT_LT((vec(c[jumps[0]]["robot_position"]) - vec(c[jumps[0]]["delta_p"]) - Eigen::Vector3d(10.0, -20.0, 5.0)).norm(), 1e-9);
}

}  // namespace
}  // namespace midhmi

#elif MIDHMI_TEST_CYCLONE
#include <gtest/gtest.h>

TEST(Ros2FastDds, AFastDdsParticipantReceivesTheCommandsAndMovesTheTarget) {
  GTEST_SKIP() << "Fast DDS (Debian's libfastrtps-dev) was not found when midhmi was configured: the interoperation test with "
                  "ROS 2's default DDS is not built (scripts/install-deps.sh --fastdds installs it)";
}
#endif
