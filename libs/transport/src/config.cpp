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

bool parse_bool(const std::string& text, const std::string& origin, const YAML::Node& node, const std::string& field) {
  if (text == "true" || text == "1" || text == "on" || text == "yes") return true;
  if (text == "false" || text == "0" || text == "off" || text == "no") return false;
  fail(origin, node, field, "must be true or false (got '" + text + "')");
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
  if (const YAML::Node sec = root["security"]) {
    if (!sec.IsMap()) fail(origin, sec, "security", "must be a map {enabled, dir}");
    for (const auto& kv : sec) {
      const auto key = kv.first.as<std::string>();
      if (key != "enabled" && key != "dir") fail(origin, kv.first, "security." + key, "unknown key (expected enabled, dir)");
    }
    if (const YAML::Node en = sec["enabled"]) {
      if (!en.IsScalar()) fail(origin, en, "security.enabled", "must be true or false");
      cfg.security.enabled = parse_bool(en.as<std::string>(), origin, en, "security.enabled");
    }
    if (sec["dir"]) {
      std::filesystem::path d(scalar(sec, "dir", "security.dir", origin));
      if (d.is_relative()) d = base_dir / d;
      cfg.security.dir = std::filesystem::absolute(d.lexically_normal());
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
  if (const char* e = std::getenv("ROADFLEET_DDS_SECURITY"); e && *e)
    security.enabled = parse_bool(e, "environment", YAML::Node(), "ROADFLEET_DDS_SECURITY");
  if (const char* d = std::getenv("ROADFLEET_DDS_SECURITY_DIR"); d && *d)
    security.dir = std::filesystem::absolute(d).lexically_normal();
  if (const char* r = std::getenv("ROADFLEET_DDS_SECURITY_ROLE"); r && *r) security.role = r;
}

std::vector<std::pair<std::string, std::string>> DdsSecurity::participant_properties() const {
  if (role.empty()) throw ConfigError("DDS security: no role set for this participant (ROADFLEET_DDS_SECURITY_ROLE)");
  if (role.find('/') != std::string::npos || role == "." || role == "..")
    throw ConfigError("DDS security: role '" + role + "': expected a role name such as fleet-solver, not a path");
  if (dir.empty())
    throw ConfigError("DDS security: field 'security.dir' (or ROADFLEET_DDS_SECURITY_DIR): missing; "
                      "make the files with tools/security/make_certs.sh DIR");
  const auto need = [&](const std::filesystem::path& f, const std::string& what) {
    if (!std::filesystem::is_regular_file(f))
      throw ConfigError("DDS security: " + what + " of role '" + role + "' not found: " + f.string() +
                        " (tools/security/make_certs.sh makes it)");
    return "file://" + f.string();  // Fast DDS 2.9 takes file://PATH (PATH absolute here)
  };
  const std::filesystem::path rd = dir / role;
  // Property names of the Fast DDS 2.9 builtin plugins (Fast DDS docs, "Security").
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", need(dir / "identity_ca.pem", "identity CA certificate")},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", need(rd / "cert.pem", "identity certificate")},
      {"dds.sec.auth.builtin.PKI-DH.private_key", need(rd / "key.pem", "private key")},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca",
       need(dir / "permissions_ca.pem", "permissions CA certificate")},
      {"dds.sec.access.builtin.Access-Permissions.governance", need(dir / "governance.p7s", "signed governance")},
      {"dds.sec.access.builtin.Access-Permissions.permissions", need(rd / "permissions.p7s", "signed permissions")},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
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
