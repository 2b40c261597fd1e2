#include "roadfleet/transport/config.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "roadfleet/transport/names.h"

#ifndef ROADFLEET_TRANSPORT_SOURCE_DIR
#define ROADFLEET_TRANSPORT_SOURCE_DIR "."
#endif

namespace roadfleet::transport {
namespace {

[[noreturn]] void fail(const std::string& origin, const YAML::Node& node, const std::string& field,
                       const std::string& what) {
  std::ostringstream os;
  os << origin;
  if (node && node.Mark().line >= 0) os << ':' << node.Mark().line + 1;
  os << ": field '" << field << "': " << what;
  throw ConfigError(os.str());
}

std::string scalar(const YAML::Node& parent, const char* key, const std::string& field, const std::string& origin) {
  const YAML::Node n = parent[key];
  if (!n) fail(origin, parent, field, "missing");
  if (!n.IsScalar()) fail(origin, n, field, "must be a string");
  const auto s = n.as<std::string>();
  if (s.empty()) fail(origin, n, field, "must not be empty");
  return s;
}

int parse_domain(const std::string& text, const std::string& origin, const YAML::Node& node,
                 const std::string& field) {
  std::size_t used = 0;
  long v = -1;
  try {
    v = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || v < 0 || v > kMaxDomainId)
    fail(origin, node, field, "must be an integer in 0.." + std::to_string(kMaxDomainId) + " (got '" + text + "')");
  return static_cast<int>(v);
}

}  // namespace

DdsConfig DdsConfig::parse(const std::string& yaml_text, const std::filesystem::path& base_dir,
                           const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
  if (!root.IsMap()) throw ConfigError(origin + ": top level must be a map with a 'dds' entry");
  const YAML::Node dds = root["dds"];
  if (!dds) fail(origin, root, "dds", "missing");
  if (!dds.IsMap()) fail(origin, dds, "dds", "must be a map");

  DdsConfig cfg;
  const YAML::Node dom = dds["domain_id"];
  if (!dom) fail(origin, dds, "dds.domain_id", "missing");
  if (!dom.IsScalar()) fail(origin, dom, "dds.domain_id", "must be an integer");
  cfg.domain_id = parse_domain(dom.as<std::string>(), origin, dom, "dds.domain_id");

  if (dds["participant_profile"])
    cfg.participant_profile = scalar(dds, "participant_profile", "dds.participant_profile", origin);

  const std::string qos = scalar(dds, "qos_file", "dds.qos_file", origin);
  std::filesystem::path qp(qos);
  if (qp.is_relative()) qp = base_dir / qp;
  qp = qp.lexically_normal();
  if (!std::filesystem::is_regular_file(qp))
    fail(origin, dds["qos_file"], "dds.qos_file", "file not found: " + qp.string());
  cfg.qos_file = std::filesystem::absolute(qp);

  if (const YAML::Node svc = root["services"]) {
    if (!svc.IsMap()) fail(origin, svc, "services", "must be a map of service name to id");
    for (const auto& kv : svc) {
      const auto name = kv.first.as<std::string>();
      if (!kv.second.IsScalar() || kv.second.as<std::string>().empty())
        fail(origin, kv.second, "services." + name, "must be a non-empty string");
      cfg.service_ids[name] = kv.second.as<std::string>();
    }
  }
  return cfg;
}

DdsConfig DdsConfig::load(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string() + ": cannot open DDS config file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), std::filesystem::absolute(file).parent_path(), file.string());
}

void DdsConfig::apply_env_overrides() {
  if (const char* d = std::getenv("ROADFLEET_DDS_DOMAIN"); d && *d)
    domain_id = parse_domain(d, "environment", YAML::Node(), "ROADFLEET_DDS_DOMAIN");
  if (const char* p = std::getenv("ROADFLEET_DDS_PROFILE"); p && *p) participant_profile = p;
  if (const char* q = std::getenv("ROADFLEET_DDS_QOS_FILE"); q && *q) {
    if (!std::filesystem::is_regular_file(q))
      throw ConfigError(std::string("environment: field 'ROADFLEET_DDS_QOS_FILE': file not found: ") + q);
    qos_file = std::filesystem::absolute(q);
  }
}

std::string DdsConfig::service_id(const std::string& name, const std::string& fallback) const {
  const auto it = service_ids.find(name);
  return it == service_ids.end() ? fallback : it->second;
}

std::filesystem::path default_qos_file() {
  return std::filesystem::path(ROADFLEET_TRANSPORT_SOURCE_DIR) / "config" / "dds" / "qos_profiles.xml";
}

int test_domain_id(int offset) { return static_cast<int>((::getpid() + offset) % 230); }

}  // namespace roadfleet::transport
