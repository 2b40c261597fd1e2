#include "roadfleet/transport/config.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <fstream>
#include <optional>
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

// The integer `text` is, if it is one in [lo, hi]; else nullopt.
std::optional<int> integer_in(const std::string& text, long lo, long hi) {
  std::size_t used = 0;
  long v = -1;
  try {
    v = std::stol(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used != text.size() || v < lo || v > hi) return std::nullopt;
  return static_cast<int>(v);
}

int parse_domain(const std::string& text, const std::string& origin, const YAML::Node& node,
                 const std::string& field) {
  const auto v = integer_in(text, 0, kMaxDomainId);
  if (!v) fail(origin, node, field, "must be an integer in 0.." + std::to_string(kMaxDomainId) + " (got '" + text + "')");
  return *v;
}

bool parse_bool(const std::string& text, const std::string& origin, const YAML::Node& node, const std::string& field) {
  if (text == "true" || text == "1" || text == "on" || text == "yes") return true;
  if (text == "false" || text == "0" || text == "off" || text == "no") return false;
  fail(origin, node, field, "must be true or false (got '" + text + "')");
}

int to_port(const std::string& text) { return integer_in(text, 1, 65535).value_or(-1); }  // -1 unless 1..65535

int parse_port(const std::string& text, const std::string& origin, const YAML::Node& node, const std::string& field) {
  const int port = to_port(text);
  if (port < 0) fail(origin, node, field, "must be a TCP/UDP port in 1..65535 (got '" + text + "')");
  return port;
}

bool is_ipv4(const std::string& text) {
  int parts = 0;
  std::size_t i = 0;
  while (i <= text.size()) {
    const std::size_t dot = text.find('.', i);
    const std::string part = text.substr(i, dot == std::string::npos ? std::string::npos : dot - i);
    if (part.empty() || part.size() > 3 || part.find_first_not_of("0123456789") != std::string::npos ||
        std::stoi(part) > 255)
      return false;
    ++parts;
    if (dot == std::string::npos) break;
    i = dot + 1;
  }
  return parts == 4;
}

std::vector<std::string> parse_interfaces(const std::vector<std::string>& items, const std::string& origin,
                                          const YAML::Node& node, const std::string& field) {
  for (const auto& a : items)
    if (!is_ipv4(a)) fail(origin, node, field, "expected IPv4 addresses such as 192.168.1.20 (got '" + a + "')");
  return items;
}

void parse_network(const YAML::Node& net, const std::string& origin, DdsNetwork& out) {
  if (!net.IsMap()) fail(origin, net, "network", "must be a map {interfaces, discovery_server, tcp_ports}");
  for (const auto& kv : net) {
    const auto key = kv.first.as<std::string>();
    if (key != "interfaces" && key != "discovery_server" && key != "tcp_ports")
      fail(origin, kv.first, "network." + key, "unknown key (expected interfaces, discovery_server, tcp_ports)");
  }
  if (const YAML::Node n = net["interfaces"]; n && !n.IsNull()) {
    if (!n.IsSequence()) fail(origin, n, "network.interfaces", "must be a list of IPv4 addresses");
    std::vector<std::string> items;
    for (const auto& a : n) {
      if (!a.IsScalar()) fail(origin, a, "network.interfaces", "must be a list of IPv4 addresses");
      items.push_back(a.as<std::string>());
    }
    out.interfaces = parse_interfaces(items, origin, n, "network.interfaces");
  }
  if (const YAML::Node n = net["discovery_server"]; n && !n.IsNull()) {
    if (!n.IsScalar()) fail(origin, n, "network.discovery_server", "must be \"host:port\"");
    try {
      split_host_port(n.as<std::string>());
    } catch (const ConfigError& e) {
      fail(origin, n, "network.discovery_server", e.what());
    }
    out.discovery_server = n.as<std::string>();
  }
  if (const YAML::Node n = net["tcp_ports"]; n && !n.IsNull()) {
    if (!n.IsMap()) fail(origin, n, "network.tcp_ports", "must be a map of role to TCP port");
    for (const auto& kv : n) {
      const auto role = kv.first.as<std::string>();
      if (!kv.second.IsScalar()) fail(origin, kv.second, "network.tcp_ports." + role, "must be a TCP port");
      out.tcp_ports[role] = parse_port(kv.second.as<std::string>(), origin, kv.second, "network.tcp_ports." + role);
    }
  }
}

}  // namespace

std::pair<std::string, int> split_host_port(const std::string& text) {
  const auto colon = text.rfind(':');
  const std::string host = colon == std::string::npos ? std::string() : text.substr(0, colon);
  const int port = colon == std::string::npos ? -1 : to_port(text.substr(colon + 1));
  if (host.empty() || host.find_first_of(" /[]:") != std::string::npos || port < 0)
    throw ConfigError("expected host:port with a port in 1..65535, e.g. 203.0.113.10:11811 (got '" + text + "')");
  return {host, port};
}

int DdsNetwork::tcp_port_for(const std::string& role) const {
  if (tcp_port_override > 0) return tcp_port_override;
  const auto it = tcp_ports.find(role);
  return it == tcp_ports.end() ? -1 : it->second;
}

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
  if (const YAML::Node net = root["network"]; net && !net.IsNull()) parse_network(net, origin, cfg.network);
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
  if (const char* i = std::getenv("ROADFLEET_DDS_INTERFACES"); i && *i) {
    std::vector<std::string> items;
    std::stringstream ss(i);
    for (std::string a; std::getline(ss, a, ',');)
      if (!a.empty()) items.push_back(a);
    network.interfaces = parse_interfaces(items, "environment", YAML::Node(), "ROADFLEET_DDS_INTERFACES");
  }
  if (const char* d = std::getenv("ROADFLEET_DDS_DISCOVERY_SERVER"); d && *d) {
    try {
      split_host_port(d);
    } catch (const ConfigError& e) {
      throw ConfigError(std::string("environment: field 'ROADFLEET_DDS_DISCOVERY_SERVER': ") + e.what());
    }
    network.discovery_server = d;
  }
  if (const char* t = std::getenv("ROADFLEET_DDS_TCP_PORT"); t && *t)
    network.tcp_port_override = parse_port(t, "environment", YAML::Node(), "ROADFLEET_DDS_TCP_PORT");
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
