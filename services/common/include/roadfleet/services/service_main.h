#pragma once
// The start-up/shutdown skeleton every service main follows (run_service), the service
// YAML (which names the DDS config), the spdlog level, and a HealthPublisher on
// fleet/health.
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
#include <functional>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include <yaml-cpp/yaml.h>

#include "roadfleet.h"
#include "roadfleet/transport/config.h"
#include "roadfleet/transport/endpoint.h"
#include "roadfleet/transport/shutdown.h"

namespace CLI {
class App;
}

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

/// Heap in use by the process's live allocations, all arenas (glibc mallinfo2: small
/// blocks in use plus mmapped ones). Unlike VmRSS it does not keep the peaks that
/// keep_freed_memory_for_reuse holds on to, so it is what a leak check reads.
std::size_t heap_in_use_bytes();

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

/// Exit codes of every service (README "Services").
enum ServiceExitCode : int {
  kExitClean = 0,             ///< done, or shut down by SIGINT/SIGTERM
  kExitRuntimeFailure = 1,    ///< failed while running (DDS, state file, ...)
  kExitBadCommandLine = 2,    ///< unknown option, missing or malformed value
  kExitBadConfiguration = 3,  ///< service/DDS YAML or a file they name (roads, pipeline, vehicles, source)
};

/// What a service's configure step hands to the skeleton.
struct ServiceIdentity {
  std::string service_id;    ///< on fleet/health and in log lines
  std::string service_kind;  ///< "fleet-solver", "profile-store", "vehicle-agent"
  transport::DdsConfig dds;
  std::chrono::milliseconds health_period{2000};
};

/// What the skeleton sets up for a service's run step: SIGINT/SIGTERM handling, the DDS
/// participant and the health publisher (state "starting" until run sets "running").
class ServiceRuntime {
 public:
  explicit ServiceRuntime(ServiceIdentity identity);
  const ServiceIdentity& identity() const { return identity_; }
  const transport::Participant& participant() const { return participant_; }
  HealthPublisher& health() { return health_; }
  const transport::ShutdownSignal& shutdown() const { return shutdown_; }

 private:
  ServiceIdentity identity_;
  transport::ShutdownSignal shutdown_;
  transport::Participant participant_;
  HealthPublisher health_;
};

/// The start-up/shutdown skeleton of every service main:
///   1. parse the command line with `app` (--help: exit 0; an error: kExitBadCommandLine);
///   2. `configure()` loads and checks the configuration and the files it names; any
///      exception is logged and exits kExitBadConfiguration;
///   3. a ServiceRuntime for the identity configure returned;
///   4. `run(runtime)` wires publishers and subscribers to the service's core, sets health
///      "running" and serves until runtime.shutdown() is requested or its work is done;
///      an exception (also from step 3) is logged and exits kExitRuntimeFailure;
///   5. health "stopping" and kExitClean.
int run_service(CLI::App& app, int argc, char** argv, const std::function<ServiceIdentity()>& configure,
                const std::function<void(ServiceRuntime&)>& run);

}  // namespace roadfleet::services
