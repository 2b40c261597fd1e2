#include "roadfleet/services/service_main.h"

#include <algorithm>
#include <malloc.h>

#include <unistd.h>

#include <set>
#include <sstream>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "roadfleet/services/pass_convert.h"
#include "roadfleet/yaml_file/yaml_file.h"

namespace roadfleet::services {
namespace fs = std::filesystem;

namespace {
[[noreturn]] void fail(const fs::path& file, const YAML::Node& node, const std::string& key, const std::string& what) {
  std::ostringstream os;
  os << file.string();
  if (node && node.Mark().line >= 0) os << ':' << node.Mark().line + 1;
  os << ": " << key << ": " << what;
  throw ServiceConfigError(os.str());
}
}  // namespace

std::string ServiceContext::get_string(const std::string& key, const std::string& fallback) const {
  const YAML::Node n = section[key];
  if (!n || n.IsNull()) return fallback;
  if (!n.IsScalar()) fail(config_path, n, section_name + "." + key, "must be a string");
  return n.as<std::string>();
}

double ServiceContext::get_double(const std::string& key, double fallback) const {
  const YAML::Node n = section[key];
  if (!n || n.IsNull()) return fallback;
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    fail(config_path, n, section_name + "." + key, "must be a number");
  }
}

long long ServiceContext::get_int(const std::string& key, long long fallback) const {
  const YAML::Node n = section[key];
  if (!n || n.IsNull()) return fallback;
  try {
    return n.as<long long>();
  } catch (const YAML::Exception&) {
    fail(config_path, n, section_name + "." + key, "must be an integer");
  }
}

bool ServiceContext::get_bool(const std::string& key, bool fallback) const {
  const YAML::Node n = section[key];
  if (!n || n.IsNull()) return fallback;
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(config_path, n, section_name + "." + key, "must be true or false");
  }
}

fs::path ServiceContext::get_path(const std::string& key, const fs::path& fallback) const {
  const std::string s = get_string(key, "");
  fs::path p = s.empty() ? fallback : fs::path(s);
  if (p.empty() || p.is_absolute()) return p;
  return config_path.parent_path() / p;
}

void ServiceContext::check_keys(std::initializer_list<const char*> known) const {
  std::set<std::string> k(known.begin(), known.end());
  for (const auto& kv : section) {
    const auto key = kv.first.as<std::string>();
    if (!k.count(key)) fail(config_path, kv.first, section_name + "." + key, "unknown key");
  }
}

ServiceContext load_service_context(const fs::path& config_file, const std::string& section_name) {
  ServiceContext c;
  c.config_path = fs::absolute(config_file);
  c.section_name = section_name;
  try {
    c.root = load_yaml_file(c.config_path);
  } catch (const std::runtime_error& e) {
    throw ServiceConfigError(e.what());
  }
  if (!c.root.IsMap()) throw ServiceConfigError(c.config_path.string() + ": must be a YAML mapping");
  for (const auto& kv : c.root) {
    const auto key = kv.first.as<std::string>();
    if (key != "dds_config" && key != "log_level" && key != "health_period_s" && key != section_name)
      fail(c.config_path, kv.first, key, "unknown key (expected dds_config, log_level, health_period_s, " +
                                            section_name + ")");
  }
  c.section = c.root[section_name] ? c.root[section_name] : YAML::Node(YAML::NodeType::Map);
  if (!c.section.IsMap()) fail(c.config_path, c.section, section_name, "must be a mapping");
  const YAML::Node dds = c.root["dds_config"];
  if (!dds || !dds.IsScalar()) fail(c.config_path, c.root, "dds_config", "missing (path of the DDS config)");
  fs::path dds_path = dds.as<std::string>();
  if (dds_path.is_relative()) dds_path = c.config_path.parent_path() / dds_path;
  c.dds = transport::DdsConfig::load(dds_path);
  c.dds.apply_env_overrides();
  if (const YAML::Node l = c.root["log_level"]) c.log_level = l.as<std::string>();
  if (const YAML::Node h = c.root["health_period_s"]) {
    double s = 0;
    try {
      s = h.as<double>();
    } catch (const YAML::Exception&) {
      s = -1;
    }
    if (!(s > 0)) fail(c.config_path, h, "health_period_s", "must be a number > 0");
    c.health_period = std::chrono::milliseconds(static_cast<long long>(s * 1000));
  }
  set_log_level(c.log_level);
  return c;
}

void set_log_level(const std::string& level) {
  const auto l = spdlog::level::from_str(level);
  if (l == spdlog::level::off && level != "off")
    throw ServiceConfigError("log_level '" + level + "': expected trace|debug|info|warn|error|critical|off");
  spdlog::set_level(l);
}

HealthPublisher::HealthPublisher(const transport::Participant& participant, std::string service_id,
                                 std::string service_kind, std::chrono::milliseconds period)
    : pub_(participant, transport::topics::kHealth),
      service_id_(std::move(service_id)),
      service_kind_(std::move(service_kind)),
      period_(period) {
  thread_ = std::thread([this] { run(); });
}

HealthPublisher::~HealthPublisher() {
  {
    std::lock_guard lk(mu_);
    stop_ = true;
    state_ = "stopping";
  }
  cv_.notify_all();
  thread_.join();
  publish_now();
}

void HealthPublisher::set(const std::string& counter, double value) {
  std::lock_guard lk(mu_);
  counters_[counter] = value;
}
void HealthPublisher::add(const std::string& counter, double delta) {
  std::lock_guard lk(mu_);
  counters_[counter] += delta;
}
double HealthPublisher::get(const std::string& counter) const {
  std::lock_guard lk(mu_);
  auto it = counters_.find(counter);
  return it == counters_.end() ? 0.0 : it->second;
}
void HealthPublisher::set_state(const std::string& state) {
  {
    std::lock_guard lk(mu_);
    state_ = state;
  }
  publish_now();
}

void HealthPublisher::publish_now() {
  fleet::Health h;
  {
    std::lock_guard lk(mu_);
    h.service_id(service_id_);
    h.service_kind(service_kind_);
    h.state(state_);
    std::vector<fleet::Counter> cs;
    for (const auto& [k, v] : counters_) {
      fleet::Counter c;
      c.name(k);
      c.value(v);
      cs.push_back(c);
    }
    h.counters(std::move(cs));
  }
  h.unix_ns(unix_now_ns());
  h.pid(static_cast<std::uint32_t>(::getpid()));
  if (!pub_.write(h)) spdlog::warn("health: write failed");
}

void HealthPublisher::run() {
  // Liveliness (rf_health_writer, MANUAL_BY_TOPIC, 2 s lease) is asserted every 0.5 s between
  // samples, whatever the period: the other services tell a dead one by it (docs/decisions.md D26).
  constexpr auto kAssertEvery = std::chrono::milliseconds(500);
  std::unique_lock lk(mu_);
  auto next = std::chrono::steady_clock::now();
  while (!stop_) {
    if (std::chrono::steady_clock::now() >= next) {
      lk.unlock();
      publish_now();
      lk.lock();
      next = std::chrono::steady_clock::now() + period_;
    } else {
      lk.unlock();
      pub_.assert_liveliness();
      lk.lock();
    }
    cv_.wait_until(lk, std::min(next, std::chrono::steady_clock::now() + kAssertEvery), [this] { return stop_; });
  }
}

ServiceRuntime::ServiceRuntime(ServiceIdentity identity)
    : identity_(std::move(identity)),
      participant_(identity_.dds),
      health_(participant_, identity_.service_id, identity_.service_kind, identity_.health_period) {}

int run_service(CLI::App& app, int argc, char** argv, const std::function<ServiceIdentity()>& configure,
                const std::function<void(ServiceRuntime&)>& run) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitClean : kExitBadCommandLine;
  }
  ServiceIdentity identity;
  try {
    identity = configure();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitBadConfiguration;
  }
  const std::string name = identity.service_id;
  // DDS Security (when on): a service authenticates as its kind (config/dds/security/permissions/).
  identity.dds.security.set_default_role(identity.service_kind);
  try {
    ServiceRuntime runtime(std::move(identity));
    if (const auto& role = runtime.participant().security_role(); !role.empty())
      spdlog::info("{}: DDS Security on: authenticated as role '{}' ({})", name, role,
                   runtime.identity().dds.security.dir.string());
    run(runtime);
    if (const int sig = runtime.shutdown().signal_number()) spdlog::info("{}: shutting down (signal {})", name, sig);
    else spdlog::info("{}: shutting down", name);
    runtime.health().set_state("stopping");
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", name, e.what());
    return kExitRuntimeFailure;
  }
  return kExitClean;
}

void keep_freed_memory_for_reuse() {
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
}

std::size_t heap_in_use_bytes() {
  const struct mallinfo2 m = mallinfo2();
  return m.uordblks + m.hblkhd;
}

}  // namespace roadfleet::services
