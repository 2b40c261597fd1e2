#pragma once
// Start-up shared by every service main: the service YAML (which names the DDS config),
// the spdlog level, and a HealthPublisher on fleet/health.
//
// Service YAML (config/services/<service>.yaml):
//   dds_config: ../dds/dds.yaml      # relative to this file; env overrides apply
//   log_level: info                  # trace|debug|info|warn|error|critical|off
//   health_period_s: 2               # > 0
//   <section>: {...}                 # the service's own keys (e.g. fleet_solver)
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include <yaml-cpp/yaml.h>

#include "roadfleet.h"
#include "roadfleet/transport/config.h"
#include "roadfleet/transport/endpoint.h"

namespace roadfleet::services {

/// Invalid service configuration: what() names file, line and key.
class ServiceConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ServiceContext {
  std::filesystem::path config_path;  ///< the service YAML (absolute)
  YAML::Node root;                    ///< its root mapping
  YAML::Node section;                 ///< root[section] (an empty map if absent)
  std::string section_name;
  transport::DdsConfig dds;           ///< loaded, env overrides applied
  std::string log_level = "info";
  std::chrono::milliseconds health_period{2000};

  /// Optional typed key of the service section; ServiceConfigError naming file:line:key.
  std::string get_string(const std::string& key, const std::string& fallback) const;
  double get_double(const std::string& key, double fallback) const;
  long long get_int(const std::string& key, long long fallback) const;
  bool get_bool(const std::string& key, bool fallback) const;
  /// A path key resolved against the config file's directory; empty if absent and fallback empty.
  std::filesystem::path get_path(const std::string& key, const std::filesystem::path& fallback = {}) const;
  /// Throws if the service section has a key not in `known` (typos fail loudly).
  void check_keys(std::initializer_list<const char*> known) const;
};

/// Loads the service YAML and its DDS config; throws ServiceConfigError / transport::ConfigError.
ServiceContext load_service_context(const std::filesystem::path& config_file, const std::string& section_name);

/// Sets spdlog's default level; throws ServiceConfigError on an unknown level name.
void set_log_level(const std::string& level);

/// Keeps freed heap memory in the process instead of returning it to the kernel after
/// every pass: a pass-sized inverse allocates a few hundred kB of vectors, and with
/// glibc's default trim threshold each call faults those pages in again, which doubles
/// the inverse's time (libs/inverse/bench: 5000-sample half-car 370 us -> 163 us).
void keep_freed_memory_for_reuse();

/// Publishes fleet::Health for one service every `period` (own thread) and on demand.
/// Counters are set from any thread. The destructor publishes state "stopping".
class HealthPublisher {
 public:
  HealthPublisher(const transport::Participant& participant, std::string service_id, std::string service_kind,
                  std::chrono::milliseconds period);
  ~HealthPublisher();
  HealthPublisher(const HealthPublisher&) = delete;
  HealthPublisher& operator=(const HealthPublisher&) = delete;

  void set(const std::string& counter, double value);
  void add(const std::string& counter, double delta = 1.0);
  double get(const std::string& counter) const;
  void set_state(const std::string& state);
  void publish_now();
  const std::string& service_id() const { return service_id_; }

 private:
  void run();
  transport::Publisher<fleet::Health> pub_;
  std::string service_id_, service_kind_;
  std::chrono::milliseconds period_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::map<std::string, double> counters_;
  std::string state_ = "starting";
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace roadfleet::services
