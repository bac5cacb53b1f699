// The ROS 2 sink's cost per command: Ros2Publisher::publish of one Decoder
// output (six DDS messages: serialization and the writers) on a
// loopback-only Cyclone domain (231, outside the tests' 1..230) with no
// subscriber. docs/ros2.md quotes the figure.
#include <benchmark/benchmark.h>

#include <cstdlib>

#include "midhmi/online/ros2_publisher.hpp"

namespace {

using midhmi::DecoderOutput;
using midhmi::online::Ros2Options;
using midhmi::online::Ros2Publisher;

const std::vector<std::string> kClasses{"Re", "CG", "SG", "LG", "HG", "PP", "TP", "LP"};

DecoderOutput output() {
  DecoderOutput o;
  o.valid = true;
  o.probabilities = Eigen::VectorXf::Constant(8, 0.125f);
  o.gesture = 1;
  o.grip_force = 7.25;
  o.hand_position = Eigen::Vector3d(0.1, 0.2, 0.3);
  o.robot_position = Eigen::Vector3d(1.5, -2.5, 0.75);
  return o;
}

Ros2Options loopback_options(int domain) {
  Ros2Options o;
  o.domain = domain;
  o.cyclone_config =
      "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
      "<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
      "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>";
  return o;
}

void BM_Ros2PublishNoSubscriber(benchmark::State& state) {
  if (!midhmi::online::ros2_available()) {
    state.SkipWithError("ROS 2 support was not built (no Cyclone DDS)");
    return;
  }
  Ros2Publisher publisher(loopback_options(231));
  const DecoderOutput out = output();
  for (auto _ : state) publisher.publish(out, kClasses);
  state.counters["failed_writes"] = double(publisher.counters().failed_writes);
}
BENCHMARK(BM_Ros2PublishNoSubscriber)->Unit(benchmark::kMicrosecond);

}  // namespace
