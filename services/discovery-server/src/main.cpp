// discovery-server: the depot's Fast DDS Discovery Server for the cellular profile. Vehicles
// and depot services (discovery clients, rf_participant_tcp_client) connect to it over TCP;
// it tells every client the participants and endpoints it must match, so no multicast or
// UDP has to cross the mobile network. Thin: the server is the service's own participant,
// created from the XML profile; it publishes fleet/health like every service, with the
// number of participants it knows. (Debian's fast-discovery-server 2.9.1 takes a TCP setup
// only from an XML file, with the port in it, and reports no health: docs/decisions.md D21.)
//
//   discovery-server --config config/services/discovery-server.yaml [--dds FILE] [--log-level L]
//
// Config (service YAML, see services/common service_main.h; paths relative to the file):
//   dds_config: ../dds/dds.yaml        # its network.discovery_server host:port: the port listened on
//   log_level: info
//   health_period_s: 2
//   discovery_server:
//     service_id: discovery-server-1
//     participant_profile: rf_participant_discovery_server   # the SERVER profile
// Exit codes (service_main.h): 0 clean shutdown, 1 runtime failure (also a port in use),
// 2 bad command line, 3 bad configuration.
#include <CLI/CLI.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <spdlog/spdlog.h>

#include "roadfleet/services/service_main.h"
#include "roadfleet/transport/names.h"
#include "roadfleet/transport/participant.h"

namespace fs = std::filesystem;
using namespace roadfleet;
using namespace roadfleet::services;
using namespace std::chrono_literals;

int main(int argc, char** argv) {
  CLI::App app{"discovery-server - the depot's Fast DDS discovery server (cellular profile)"};
  fs::path config_file, dds_file;
  std::string log_level;
  app.add_option("--config", config_file, "service YAML (config/services/discovery-server.yaml)")->required();
  app.add_option("--dds", dds_file, "DDS config YAML (overrides the service YAML's dds_config)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error (overrides log_level)");

  auto configure = [&] {
    ServiceContext ctx = load_service_context(config_file, "discovery_server");
    ctx.check_keys({"service_id", "participant_profile"});
    if (!log_level.empty()) set_log_level(log_level);
    if (!dds_file.empty()) {
      ctx.dds = transport::DdsConfig::load(dds_file);
      ctx.dds.apply_env_overrides();
    }
    ctx.dds.participant_profile = ctx.get_string(
        "participant_profile", std::string(transport::profiles::kParticipantDiscoveryServer));
    const std::string service_id = ctx.get_string("service_id", "discovery-server");
    return ServiceIdentity{service_id, "discovery-server", ctx.dds, ctx.health_period};
  };

  auto run = [&](ServiceRuntime& rt) {
    const std::string& service_id = rt.identity().service_id;
    const auto& net = rt.identity().dds.network;
    auto& health = rt.health();
    health.set_state("running");
    spdlog::info("{}: discovery server on DDS domain {} ({}), clients connect to {}", service_id,
                 rt.identity().dds.domain_id, rt.identity().dds.participant_profile,
                 net.discovery_server.empty() ? std::string("the profile's port") : net.discovery_server);
    std::size_t known = 0;
    while (!rt.shutdown().requested()) {
      std::vector<eprosima::fastrtps::rtps::InstanceHandle_t> handles;
      rt.participant().native()->get_discovered_participants(handles);
      if (handles.size() != known) {
        spdlog::info("{}: {} participants known", service_id, handles.size());
        known = handles.size();
      }
      health.set("participants", static_cast<double>(known));
      rt.shutdown().wait_for(500ms);
    }
  };
  return run_service(app, argc, argv, configure, run);
}
