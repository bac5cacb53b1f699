// The ROS 2 sink on Cyclone DDS: one DDS writer per topic with the QoS,
// USER_DATA and wire types of a ROS 2 publisher on rmw_cyclonedds_cpp, and
// a reader for robot_pose (docs/ros2.md).
#include <dds/dds.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <set>

#include "midhmi/core/error.hpp"
#include "midhmi/online/ros2_names.hpp"
#include "midhmi/online/ros2_publisher.hpp"
#include "midhmi/online/ros2_standard_types.hpp"
#include "ros2_dds_domain.hpp"
#include "ros2_messages.h"

namespace midhmi::online {
namespace {

constexpr const char* kPoseStampedType = "geometry_msgs/msg/PoseStamped";

struct TopicSpec {
  const char* name;
  const char* ros_type;
  const dds_topic_descriptor_t* descriptor;
};

// In the order of kRos2PublishedTopics.
const TopicSpec kTopics[] = {
    {"target_pose", kPoseStampedType, &geometry_msgs_msg_dds__PoseStamped__desc},
    {"hand_pose", kPoseStampedType, &geometry_msgs_msg_dds__PoseStamped__desc},
    {"grip_force", "std_msgs/msg/Float64", &std_msgs_msg_dds__Float64__desc},
    {"gesture", "std_msgs/msg/String", &std_msgs_msg_dds__String__desc},
    {"gesture_probabilities", "std_msgs/msg/Float32MultiArray", &std_msgs_msg_dds__Float32MultiArray__desc},
    {"valid", "std_msgs/msg/Bool", &std_msgs_msg_dds__Bool__desc},
};
constexpr std::size_t kTopicCount = std::size(kTopics);
static_assert(kTopicCount == std::size(kRos2PublishedTopics));
enum TopicIndex { kTarget, kHand, kGrip, kGesture, kProbabilities, kValid };

// History depth of the writers: rmw_qos_profile_default's.
constexpr int kDepth = 10;
// Cyclone's "max blocking time" of a reliable writer: 0, so that a
// subscriber far behind costs a refused message, never a stalled decoder.
constexpr dds_duration_t kMaxBlocking = 0;

// Takes every sample waiting on `reader`, `Batch` at a time on loan, and
// hands each with its info to `on_sample`; each batch's loan is returned
// before the next is taken.
template <std::size_t Batch, class OnSample>
void take_all(dds_entity_t reader, OnSample&& on_sample) {
  void* samples[Batch] = {};
  dds_sample_info_t infos[Batch];
  for (;;) {
    const dds_return_t n = dds_take(reader, samples, infos, Batch, Batch);
    if (n <= 0) break;
    for (dds_return_t i = 0; i < n; ++i) on_sample(samples[i], infos[i]);
    dds_return_loan(reader, samples, n);
    if (n < dds_return_t(Batch)) break;
  }
}

// (domain, namespace) pairs published by this process: a second publisher
// on the same names is refused rather than doubling every command.
std::mutex& claims_mutex() {
  static std::mutex m;
  return m;
}
std::set<std::pair<int, std::string>>& claims() {
  static std::set<std::pair<int, std::string>> c;
  return c;
}

struct QosDeleter {
  void operator()(dds_qos_t* q) const noexcept { dds_delete_qos(q); }
};
using Qos = std::unique_ptr<dds_qos_t, QosDeleter>;

Qos writer_qos(const std::string& user_data) {
  Qos q(dds_create_qos());
  dds_qset_writer_data_lifecycle(q.get(), false);  // no dispose on deletion, as rmw_cyclonedds_cpp
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, kDepth);
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, kMaxBlocking);
  dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
  dds_qset_liveliness(q.get(), DDS_LIVELINESS_AUTOMATIC, DDS_INFINITY);
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;  // plain CDR, as ROS 2 writes
  dds_qset_data_representation(q.get(), 1, &xcdr1);
  dds_qset_userdata(q.get(), user_data.data(), user_data.size());
  return q;
}

// Best effort keeps the newest pose and matches reliable and best-effort
// robot publishers alike.
Qos robot_pose_qos(const std::string& user_data) {
  Qos q(dds_create_qos());
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_reliability(q.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
  dds_qset_liveliness(q.get(), DDS_LIVELINESS_AUTOMATIC, DDS_INFINITY);
  const dds_data_representation_id_t both[] = {DDS_DATA_REPRESENTATION_XCDR1, DDS_DATA_REPRESENTATION_XCDR2};
  dds_qset_data_representation(q.get(), 2, both);
  dds_qset_userdata(q.get(), user_data.data(), user_data.size());
  return q;
}

std::string guid_text(const dds_guid_t& g) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < sizeof g.v; ++i) {
    if (i == 12) s += ':';
    s += kHex[g.v[i] >> 4];
    s += kHex[g.v[i] & 0xf];
  }
  return s;
}

bool same_participant(const dds_guid_t& endpoint_participant, const dds_guid_t& ours) {
  return std::equal(std::begin(ours.v), std::end(ours.v), std::begin(endpoint_participant.v));
}

// The value of "typehash=" in an endpoint's USER_DATA, if it announces one.
std::string announced_type_hash(const dds_qos_t* qos) {
  void* value = nullptr;
  size_t size = 0;
  if (!qos || !dds_qget_userdata(qos, &value, &size) || !value) return {};
  const std::string data(static_cast<const char*>(value), size);
  dds_free(value);
  const std::size_t at = data.find("typehash=");
  if (at == std::string::npos) return {};
  const std::size_t end = data.find(';', at);
  return data.substr(at + 9, end == std::string::npos ? std::string::npos : end - at - 9);
}

[[noreturn]] void dds_failed(const std::string& what, dds_return_t rc) {
  throw ConfigError("ROS 2: Cyclone DDS could not " + what + ": " + dds_strretcode(rc));
}

}  // namespace

bool ros2_available() noexcept { return true; }

struct Ros2Publisher::Impl {
  Ros2Options options;
  int domain_id = 0;
  std::shared_ptr<Ros2DdsDomain> domain;
  bool claimed = false;
  dds_entity_t participant = 0;
  dds_guid_t participant_guid{};
  std::string dds_topics[kTopicCount];
  std::string type_hashes[kTopicCount];
  dds_entity_t writers[kTopicCount] = {};
  bool write_failure_reported[kTopicCount] = {};
  std::string robot_pose_topic;
  std::string pose_type_hash;
  dds_entity_t robot_reader = 0;
  dds_entity_t publications = 0;  // the built-in DCPSPublication reader
  std::set<std::string> reported_writers, reported_frames;
  long reported_rejections = 0;
  std::vector<std::string> warnings;
  Ros2Counters counters;

  // Reused messages; their strings point into these members and the class names.
  geometry_msgs_msg_dds__PoseStamped_ target{}, hand{};
  std_msgs_msg_dds__Float64_ grip{};
  std_msgs_msg_dds__String_ gesture{};
  std_msgs_msg_dds__Float32MultiArray_ probabilities{};
  std_msgs_msg_dds__MultiArrayDimension_ dimension{};
  std_msgs_msg_dds__Bool_ valid{};
  std::vector<std::string> class_names;  // those the label was built from
  std::string label;
  std::vector<float> data;

  explicit Impl(const Ros2Options& o) : options(o) {
    ros2_check_namespace(options.ns);
    if (options.domain) {
      if (*options.domain < 0 || *options.domain > kRos2MaxDomainId)
        throw ConfigError("ROS 2: domain id " + std::to_string(*options.domain) + " is out of range (0.." +
                          std::to_string(kRos2MaxDomainId) + "; ROS 2 recommends 0..101)");
      domain_id = *options.domain;
    } else {
      domain_id = ros2_domain_from_environment();
    }
    std::string config, source;
    if (options.cyclone_config) {
      config = *options.cyclone_config;
      source = "the configuration given ('" + config + "')";
    } else if (const char* env = std::getenv("CYCLONEDDS_URI"); env && *env) {
      config = env;
      source = "CYCLONEDDS_URI ('" + config + "')";
    } else {
      source = "Cyclone DDS's defaults (CYCLONEDDS_URI unset)";
    }
    {
      std::lock_guard lock(claims_mutex());
      if (!claims().insert({domain_id, options.ns}).second)
        throw ConfigError("ROS 2: this process already publishes the namespace " + options.ns + " on DDS domain " +
                          std::to_string(domain_id) + "; a second publisher would send every message twice");
      claimed = true;
    }
    try {
      open(config, source);
    } catch (...) {
      release();
      throw;
    }
  }

  ~Impl() { release(); }

  void release() noexcept {
    if (participant > 0) dds_delete(participant);  // and its topics, writers and readers
    participant = 0;
    domain.reset();
    if (claimed) {
      std::lock_guard lock(claims_mutex());
      claims().erase({domain_id, options.ns});
      claimed = false;
    }
  }

  void open(const std::string& config, const std::string& source) {
    domain = Ros2DdsDomain::acquire(domain_id, config, source, warnings);
    {
      // rmw_cyclonedds_cpp's participant USER_DATA, so that ROS 2 tools see an ordinary participant.
      Qos q(dds_create_qos());
      const std::string enclave = "enclave=/;";
      dds_qset_userdata(q.get(), enclave.data(), enclave.size());
      participant = dds_create_participant(dds_domainid_t(domain_id), q.get(), nullptr);
      if (participant < 0) {
        const dds_return_t rc = participant;
        participant = 0;
        dds_failed("create a participant on DDS domain " + std::to_string(domain_id), rc);
      }
    }
    if (const dds_return_t rc = dds_get_guid(participant, &participant_guid); rc < 0) dds_failed("read its participant's GUID", rc);
    const auto& types = ros2_standard_types();
    for (std::size_t i = 0; i < kTopicCount; ++i) {
      dds_topics[i] = ros2_dds_topic_name(ros2_topic_name(options.ns, kTopics[i].name));
      type_hashes[i] = ros2_type_hash(kTopics[i].ros_type, types);
      const dds_entity_t topic = dds_create_topic(participant, kTopics[i].descriptor, dds_topics[i].c_str(), nullptr, nullptr);
      if (topic < 0) dds_failed("create the topic " + dds_topics[i], topic);
      writers[i] = dds_create_writer(participant, topic, writer_qos("typehash=" + type_hashes[i] + ";").get(), nullptr);
      if (writers[i] < 0) dds_failed("create a writer on " + dds_topics[i], writers[i]);
    }
    robot_pose_topic = ros2_dds_topic_name(ros2_topic_name(options.ns, kRos2RobotPoseTopic));
    pose_type_hash = ros2_type_hash(kPoseStampedType, types);
    const dds_entity_t topic =
        dds_create_topic(participant, &geometry_msgs_msg_dds__PoseStamped__desc, robot_pose_topic.c_str(), nullptr, nullptr);
    if (topic < 0) dds_failed("create the topic " + robot_pose_topic, topic);
    robot_reader = dds_create_reader(participant, topic, robot_pose_qos("typehash=" + pose_type_hash + ";").get(), nullptr);
    if (robot_reader < 0) dds_failed("create a reader on " + robot_pose_topic, robot_reader);
    publications = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
    if (publications < 0) dds_failed("read the built-in DCPSPublication topic", publications);

    for (auto* m : {&target, &hand}) m->header.frame_id = const_cast<char*>(options.frame_id.c_str());
    probabilities.layout.dim._buffer = &dimension;
    probabilities.layout.dim._length = probabilities.layout.dim._maximum = 1;
    probabilities.layout.dim._release = false;
    probabilities.data._release = false;
    gesture.data = const_cast<char*>("");
    dimension.label = const_cast<char*>("");
  }

  void set_label(std::span<const std::string> names) {
    if (std::equal(names.begin(), names.end(), class_names.begin(), class_names.end())) return;
    class_names.assign(names.begin(), names.end());
    label.clear();
    for (std::size_t c = 0; c < class_names.size(); ++c) label += (c ? "," : "") + class_names[c];
    dimension.label = const_cast<char*>(label.c_str());
  }

  void write(std::size_t topic, const void* message) {
    const dds_return_t rc = dds_write(writers[topic], message);
    if (rc >= 0) return;
    ++counters.failed_writes;
    if (!write_failure_reported[topic]) {
      write_failure_reported[topic] = true;
      warnings.push_back("ROS 2: Cyclone DDS refused a message on " + dds_topics[topic] + " (" + dds_strretcode(rc) +
                         "); further refusals are only counted");
    }
  }

  void publish(const DecoderOutput& out, std::span<const std::string> names) {
    const auto now = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
    const auto sec = now / 1000000000, nanosec = now % 1000000000;
    auto fill = [&](geometry_msgs_msg_dds__PoseStamped_& m, const Eigen::Vector3d& p, const Quatd& q) {
      m.header.stamp.sec = std::int32_t(sec);
      m.header.stamp.nanosec = std::uint32_t(nanosec);
      m.pose.position = {p.x(), p.y(), p.z()};
      m.pose.orientation = {q.x(), q.y(), q.z(), q.w()};
    };
    fill(target, out.robot_position, out.robot_orientation);
    fill(hand, out.hand_position, out.hand_orientation);
    grip.data = out.grip_force;
    const bool named = out.gesture >= 0 && std::size_t(out.gesture) < names.size();
    gesture.data = const_cast<char*>(named ? names[std::size_t(out.gesture)].c_str() : "");
    set_label(names);
    data.assign(out.probabilities.data(), out.probabilities.data() + out.probabilities.size());
    dimension.size = dimension.stride = std::uint32_t(data.size());
    probabilities.data._buffer = data.data();
    probabilities.data._length = probabilities.data._maximum = std::uint32_t(data.size());
    valid.data = out.valid;
    if (out.has_pose) {  // a session without a hand pose has no pose and no position target to send
      write(kTarget, &target);
      write(kHand, &hand);
    }
    write(kGrip, &grip);
    write(kGesture, &gesture);
    write(kProbabilities, &probabilities);
    write(kValid, &valid);
    ++counters.outputs;
  }

  void reject(const std::string& why) {
    ++counters.rejected_poses;
    if (reported_rejections++ < 10) warnings.push_back("ROS 2: robot pose refused: " + why);
  }

  std::optional<RobotPose> take_robot_pose() {
    std::optional<RobotPose> newest;
    take_all<8>(robot_reader, [&](void* sample, const dds_sample_info_t& info) {
      if (!info.valid_data) return;
      const auto& m = *static_cast<const geometry_msgs_msg_dds__PoseStamped_*>(sample);
      const std::string_view frame = m.header.frame_id ? m.header.frame_id : "";
      const auto& p = m.pose.position;
      const auto& o = m.pose.orientation;
      if (!frame.empty() && frame != options.frame_id) {
        ++counters.rejected_poses;
        if (reported_frames.insert(std::string(frame)).second)
          warnings.push_back("ROS 2: robot pose refused: frame '" + std::string(frame) + "' on " + robot_pose_topic + ", expected '" +
                             options.frame_id + "' (the frame of the targets)");
        return;
      }
      if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) {
        reject("position not finite");
        return;
      }
      const double norm = std::sqrt(o.w * o.w + o.x * o.x + o.y * o.y + o.z * o.z);
      const auto q = Quatd::try_from_wxyz(o.w, o.x, o.y, o.z);
      if (!q || std::abs(norm - 1.0) > 0.1) {
        reject("orientation (x, y, z, w) = (" + std::to_string(o.x) + ", " + std::to_string(o.y) + ", " + std::to_string(o.z) +
               ", " + std::to_string(o.w) + ") is not a unit quaternion");
        return;
      }
      newest = RobotPose{Eigen::Vector3d(p.x, p.y, p.z), *q, double(m.header.stamp.sec) + 1e-9 * double(m.header.stamp.nanosec)};
      ++counters.robot_poses;
    });
    return newest;
  }

  // Writers of other participants on these topics, from DDS discovery.
  void check_writers() {
    take_all<16>(publications, [&](void* sample, const dds_sample_info_t& info) {
      if (!info.valid_data || info.instance_state != DDS_IST_ALIVE) return;
      const auto& e = *static_cast<const dds_builtintopic_endpoint_t*>(sample);
      if (same_participant(e.participant_key, participant_guid) || !e.topic_name) return;
      const std::string topic = e.topic_name, type = e.type_name ? e.type_name : "";
      const std::string writer = guid_text(e.key);
      if (topic == robot_pose_topic) {
        check_robot_pose_writer(e, type, writer);
        return;
      }
      const auto* ours = std::find(std::begin(dds_topics), std::end(dds_topics), topic);
      if (ours == std::end(dds_topics) || !reported_writers.insert(writer).second) return;
      warnings.push_back("ROS 2: another DDS writer (" + writer + ", type " + type + ") also publishes " + topic + " on domain " +
                         std::to_string(domain_id) + ": subscribers receive both; is a second midhmi running with this namespace?");
    });
  }

  void check_robot_pose_writer(const dds_builtintopic_endpoint_t& e, const std::string& type, const std::string& writer) {
    const std::string expected_type = ros2_dds_type_name(kPoseStampedType);
    if (type != expected_type) {
      if (reported_writers.insert(writer).second)
        warnings.push_back("ROS 2: a writer (" + writer + ") on " + robot_pose_topic + " has type " + type + ", not " + expected_type +
                           " (geometry_msgs/msg/PoseStamped): its poses are not received");
      return;
    }
    const std::string hash = announced_type_hash(e.qos);
    if (!hash.empty() && hash != pose_type_hash && reported_writers.insert(writer).second)
      warnings.push_back("ROS 2: a writer (" + writer + ") on " + robot_pose_topic + " announces the type hash " + hash + ", not " +
                         pose_type_hash + ": its geometry_msgs/msg/PoseStamped is another definition");
  }
};

Ros2Publisher::Ros2Publisher(const Ros2Options& options) : impl_(std::make_unique<Impl>(options)) {}
Ros2Publisher::~Ros2Publisher() = default;
Ros2Publisher::Ros2Publisher(Ros2Publisher&&) noexcept = default;
Ros2Publisher& Ros2Publisher::operator=(Ros2Publisher&&) noexcept = default;

void Ros2Publisher::publish(const DecoderOutput& out, std::span<const std::string> class_names) { impl_->publish(out, class_names); }
std::optional<RobotPose> Ros2Publisher::take_robot_pose() { return impl_->take_robot_pose(); }
std::vector<std::string> Ros2Publisher::take_warnings() {
  impl_->check_writers();
  std::vector<std::string> w;
  w.swap(impl_->warnings);
  return w;
}
const Ros2Counters& Ros2Publisher::counters() const noexcept { return impl_->counters; }
int Ros2Publisher::domain() const noexcept { return impl_->domain_id; }
const std::string& Ros2Publisher::ros_namespace() const noexcept { return impl_->options.ns; }

}  // namespace midhmi::online
