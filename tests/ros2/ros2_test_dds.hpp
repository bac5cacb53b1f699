#pragma once
// What the ROS 2 tests need of Cyclone DDS on the loopback only: a Cyclone
// configuration restricted to 127.0.0.1 (no multicast, the one peer
// 127.0.0.1), a domain id of this process's own, a participant and its
// readers and writers, the serialized bytes of samples, and a reader of
// plain CDR driven by a ROS 2 type description.
#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "midhmi/online/ros2_type_hash.hpp"
#include "ros2_messages.h"

namespace midhmi::test {

/// The Cyclone configuration of the tests: the loopback interface only,
/// multicast off, 127.0.0.1 the only peer; with a config trace to
/// `trace_file` when it is not empty.
std::string loopback_cyclone_config(const std::string& trace_file = "");

/// A domain id for this process (1..230, from the pid), so that tests
/// running side by side do not see each other.
int test_domain();

/// Waits up to `timeout_s` for `done`, polling every 5 ms.
bool wait_until(const std::function<bool()>& done, double timeout_s);

/// A participant of the test in `domain` (created, or joined when this
/// process already has that domain), deleted with this object.
class TestParticipant {
 public:
  explicit TestParticipant(int domain);
  ~TestParticipant();
  TestParticipant(const TestParticipant&) = delete;
  TestParticipant& operator=(const TestParticipant&) = delete;
  dds_entity_t handle() const { return participant_; }
  /// A reliable keep-all reader (or writer) on a DDS topic of that type.
  dds_entity_t reader(const dds_topic_descriptor_t& type, const std::string& topic);
  dds_entity_t writer(const dds_topic_descriptor_t& type, const std::string& topic);

 private:
  dds_entity_t domain_ = 0, participant_ = 0;
};

/// Every sample waiting in `reader`, as the bytes on the wire: the
/// encapsulation header and the CDR payload.
std::vector<std::vector<std::uint8_t>> take_serialized(dds_entity_t reader);

/// The number of remote endpoints matched with a reader or a writer.
int matched(dds_entity_t entity);

/// The values of a plain-CDR (XCDR1, little endian) sample read field by
/// field in the order of `type`'s description, as "path=value" strings
/// (floats with 9 significant digits, doubles with 17). Fails the test on
/// bytes left over or missing.
std::vector<std::string> read_cdr(const std::vector<std::uint8_t>& bytes, const std::string& type,
                                  const std::vector<online::Ros2TypeDescription>& known);

}  // namespace midhmi::test
