#include "ros2_dds_domain.hpp"

#include <dds/dds.h>

#include <map>
#include <mutex>

#include "midhmi/core/error.hpp"

namespace midhmi::online {
namespace {

std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}
std::map<int, std::weak_ptr<Ros2DdsDomain>>& registry() {
  static std::map<int, std::weak_ptr<Ros2DdsDomain>> r;
  return r;
}

// Cyclone's log lines while the domain is created: the reasons it gives for
// refusing a configuration ("can't open configuration file ...",
// "config: //CycloneDDS/Domain/General: Bogus: unknown element ...").
// (The messages of the configuration reader carry no usable domain id, so
// all messages of that moment are taken.)
struct LogCapture {
  std::mutex mutex;
  std::string text;
};

extern "C" void capture_log(void* arg, const dds_log_data_t* data) {
  auto* capture = static_cast<LogCapture*>(arg);
  if (!(data->priority & (DDS_LC_FATAL | DDS_LC_ERROR | DDS_LC_WARNING))) return;
  std::string line(data->message, data->size);  // without the header the default sink prints
  while (!line.empty() && (line.back() == '\n' || line.back() == ' ')) line.pop_back();
  std::lock_guard lock(capture->mutex);
  if (!capture->text.empty()) capture->text += "; ";
  capture->text += line;
}

}  // namespace

std::shared_ptr<Ros2DdsDomain> Ros2DdsDomain::acquire(int id, const std::string& config, const std::string& config_source,
                                                      std::vector<std::string>& warnings) {
  std::lock_guard lock(registry_mutex());
  if (auto existing = registry()[id].lock()) {
    if (existing->config_ != config)
      throw ConfigError("ROS 2: DDS domain " + std::to_string(id) +
                        " is already open in this process with another Cyclone DDS configuration");
    return existing;
  }
  LogCapture capture;
  dds_set_log_sink(capture_log, &capture);
  const dds_entity_t handle = dds_create_domain(dds_domainid_t(id), config.c_str());
  dds_set_log_sink(nullptr, nullptr);  // Cyclone's default sink again
  std::shared_ptr<Ros2DdsDomain> domain;
  if (handle == DDS_RETCODE_PRECONDITION_NOT_MET) {
    // Created by other code of this process (its own participants): join it as it is.
    warnings.push_back("ROS 2: DDS domain " + std::to_string(id) +
                       " was already created in this process by other code; its Cyclone DDS configuration is used, not " +
                       config_source);
    domain.reset(new Ros2DdsDomain(id, 0, config));
  } else if (handle < 0) {
    throw ConfigError("ROS 2: Cyclone DDS could not create DDS domain " + std::to_string(id) + " with " + config_source + ": " +
                      (capture.text.empty() ? std::string(dds_strretcode(handle)) : capture.text));
  } else {
    if (!capture.text.empty()) warnings.push_back("ROS 2: Cyclone DDS, reading " + config_source + ": " + capture.text);
    domain.reset(new Ros2DdsDomain(id, handle, config));
  }
  registry()[id] = domain;
  return domain;
}

Ros2DdsDomain::~Ros2DdsDomain() {
  // Under the registry's lock, so that a publisher opening the same domain
  // meanwhile waits for the deletion instead of finding it half gone.
  std::lock_guard lock(registry_mutex());
  if (handle_ > 0) dds_delete(handle_);
  const auto it = registry().find(id_);
  if (it != registry().end() && it->second.expired()) registry().erase(it);
}

}  // namespace midhmi::online
