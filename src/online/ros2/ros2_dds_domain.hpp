#pragma once
// A Cyclone DDS domain opened the way rmw_cyclonedds_cpp opens it: with the
// configuration a ROS 2 user gives in CYCLONEDDS_URI (or the caller's), once
// per domain id in the process, shared by the publishers in it. Cyclone's
// own messages while it reads the configuration are caught, so that a bad
// configuration is reported in the exception instead of in stray log lines.
#include <memory>
#include <string>
#include <vector>

namespace midhmi::online {

class Ros2DdsDomain {
 public:
  /// The domain `id` with `config`, opened now or shared with another
  /// publisher of this process (which must have asked for the same config).
  /// A domain this process's other code already created is used as it is,
  /// with a warning. Throws ConfigError naming the domain, where the
  /// configuration came from and Cyclone's message.
  static std::shared_ptr<Ros2DdsDomain> acquire(int id, const std::string& config, const std::string& config_source,
                                                std::vector<std::string>& warnings);
  ~Ros2DdsDomain();
  Ros2DdsDomain(const Ros2DdsDomain&) = delete;
  Ros2DdsDomain& operator=(const Ros2DdsDomain&) = delete;

  int id() const noexcept { return id_; }

 private:
  Ros2DdsDomain(int id, int handle, std::string config) : id_(id), handle_(handle), config_(std::move(config)) {}
  int id_;
  int handle_;  // 0 when the domain was not created here (and so is not deleted here)
  std::string config_;
};

}  // namespace midhmi::online
