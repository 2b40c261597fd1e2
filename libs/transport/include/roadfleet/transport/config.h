#pragma once
// DDS configuration (config/dds/dds.yaml). Light header: no Fast DDS includes.
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace roadfleet::transport {

/// Invalid or unreadable DDS configuration. what() names the file, line and field,
/// e.g. "dds.yaml:3: field 'dds.domain_id': must be an integer in 0..232 (got 300)".
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Largest usable DDS domain id with the default RTPS port mapping
/// (port = 7400 + 250 * domain + offsets must stay below 65536).
inline constexpr int kMaxDomainId = 232;

/// DDS Security (OMG DDS Security 1.1 with the Fast DDS builtin plugins: PKI-DH
/// authentication, Access-Permissions, AES-GCM-GMAC). The files are made by
/// tools/security/make_certs.sh into `dir`:
///   dir/identity_ca.pem, dir/permissions_ca.pem, dir/governance.p7s,
///   dir/<role>/cert.pem, dir/<role>/key.pem, dir/<role>/permissions.p7s.
/// The role is the participant's part in the fleet (vehicle-agent, fleet-solver,
/// profile-store, fleetctl, fleetctl-admin): each program sets its own with
/// set_default_role(); ROADFLEET_DDS_SECURITY_ROLE overrides it (e.g. fleetctl-admin).
struct DdsSecurity {
  bool enabled = false;
  std::filesystem::path dir;  ///< absolute after load() (relative to dds.yaml)
  std::string role;

  /// Sets `role` unless the environment or an earlier call already set one.
  void set_default_role(const std::string& program_role) {
    if (role.empty()) role = program_role;
  }
  /// Fast DDS participant properties (name, value) for `role`. Throws ConfigError naming
  /// the role and the missing file, or when no role is set.
  std::vector<std::pair<std::string, std::string>> participant_properties() const;
};

/// Where the participants of a deployment across machines listen and find each other
/// (dds.yaml `network`, env overrides). The XML profile says how (UDP multicast on a LAN,
/// TCP with a discovery server over cellular); this says where: addresses and ports are
/// deployment, not QoS (docs/decisions.md D21). Unset fields leave the profile as it is.
struct DdsNetwork {
  /// Interface whitelist (IPv4 addresses) of the profile's UDPv4/TCPv4 transports; empty: the
  /// profile's own (every interface for the LAN and cellular profiles).
  std::vector<std::string> interfaces;
  /// The depot's discovery server, "host:port" (host an IPv4 address or a name). Replaces the
  /// address and port of the profile's discovery servers (CLIENT profiles) or, for the
  /// SERVER profile, the port it listens on. Empty: the profile's own.
  std::string discovery_server;
  /// TCP listening port per role (fleet-solver, profile-store, fleet-web, vehicle-agent,
  /// fleetctl, discovery-server, ...): each participant on a host needs its own. Used by TCP
  /// profiles only; a role not listed keeps the profile's port.
  std::map<std::string, int> tcp_ports;
  /// ROADFLEET_DDS_TCP_PORT: this process's port, over tcp_ports; -1: none given.
  int tcp_port_override = -1;

  /// The TCP listening port for `role`: the override, else tcp_ports[role], else -1.
  int tcp_port_for(const std::string& role) const;
  bool empty() const { return interfaces.empty() && discovery_server.empty() && tcp_ports.empty() && tcp_port_override < 0; }
};

/// "host:port" split and checked (port 1..65535); ConfigError saying what was expected.
std::pair<std::string, int> split_host_port(const std::string& text);

struct DdsConfig {
  int domain_id = 0;
  std::string participant_profile = "rf_participant_udp_loopback";
  std::filesystem::path qos_file;                    ///< absolute after load()
  std::map<std::string, std::string> service_ids;    ///< e.g. {"fleet_solver": "solver-1"}
  DdsSecurity security;                              ///< off unless dds.yaml or env turn it on
  DdsNetwork network;                                ///< addresses and ports across machines (optional)

  /// Parses YAML text. Relative `qos_file` is resolved against base_dir; `origin` names
  /// the source in error messages. Schema:
  ///   dds: {domain_id: int 0..232, participant_profile: str, qos_file: path}
  ///   services: {<name>: <id>, ...}        (optional)
  ///   security: {enabled: bool, dir: path} (optional; off by default)
  ///   network: {interfaces: [ipv4, ...], discovery_server: "host:port",
  ///             tcp_ports: {<role>: port, ...}}          (optional; see DdsNetwork)
  /// Throws ConfigError naming the field on any missing/ill-typed/out-of-range value,
  /// and when qos_file does not exist.
  static DdsConfig parse(const std::string& yaml_text, const std::filesystem::path& base_dir,
                         const std::string& origin = "<yaml>");
  /// Loads a file (relative qos_file resolved against the file's directory).
  static DdsConfig load(const std::filesystem::path& file);

  /// Environment overrides, applied after loading: ROADFLEET_DDS_DOMAIN (int),
  /// ROADFLEET_DDS_PROFILE, ROADFLEET_DDS_QOS_FILE, ROADFLEET_DDS_SECURITY (1/0, true/false),
  /// ROADFLEET_DDS_SECURITY_DIR, ROADFLEET_DDS_SECURITY_ROLE, ROADFLEET_DDS_INTERFACES
  /// (comma-separated IPv4 addresses), ROADFLEET_DDS_DISCOVERY_SERVER (host:port),
  /// ROADFLEET_DDS_TCP_PORT (this process's TCP listening port). Throws ConfigError on bad values.
  void apply_env_overrides();

  /// Service id for `name`, or `fallback` when not configured.
  std::string service_id(const std::string& name, const std::string& fallback) const;
};

/// The repository's default QoS file (config/dds/qos_profiles.xml under the source tree
/// this library was built from).
std::filesystem::path default_qos_file();

/// A DDS domain for tests: (pid + offset) % 230, so parallel test processes differ.
int test_domain_id(int offset = 0);

}  // namespace roadfleet::transport
