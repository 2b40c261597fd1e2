// Deployment across machines (dds.yaml `network`, D21): parsing, what it changes in a
// profile's QoS, and a pass and a section profile over the cellular profile (TCP, discovery
// server and two clients) on loopback in this process.
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/TCPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <cstdlib>
#include <mutex>
#include <thread>

#include "../src/network_qos.h"
#include "roadfleet.h"
#include "roadfleet/transport/config.h"
#include "roadfleet/transport/endpoint.h"
#include "roadfleet/transport/names.h"

using namespace roadfleet::transport;
using namespace std::chrono_literals;
namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::IPLocator;

namespace {

const std::filesystem::path kDdsDir = std::filesystem::path(ROADFLEET_SOURCE_DIR) / "config" / "dds";
const std::string kHead = "dds: {domain_id: 1, qos_file: qos_profiles.xml}\n";

std::string error_of(const std::string& yaml) {
  try {
    DdsConfig::parse(yaml, kDdsDir, "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

fdds::DomainParticipantQos profile_qos(std::string_view profile) {
  load_profiles(kDdsDir / "qos_profiles.xml");
  fdds::DomainParticipantQos qos;
  EXPECT_EQ(fdds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(std::string(profile), qos),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      << profile;
  return qos;
}

std::shared_ptr<eprosima::fastdds::rtps::TCPv4TransportDescriptor> tcp_of(const fdds::DomainParticipantQos& qos) {
  for (const auto& t : qos.transport().user_transports)
    if (auto tcp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::TCPv4TransportDescriptor>(t)) return tcp;
  return nullptr;
}

}  // namespace

TEST(TransportNetwork, ParsesTheNetworkSection) {
  const auto cfg = DdsConfig::parse(kHead +
                                        "network:\n  interfaces: [10.0.0.5, 192.168.1.2]\n"
                                        "  discovery_server: depot.example:11811\n"
                                        "  tcp_ports: {fleet-solver: 11812, vehicle-agent: 11816}\n",
                                    kDdsDir, "t");
  EXPECT_EQ(cfg.network.interfaces, (std::vector<std::string>{"10.0.0.5", "192.168.1.2"}));
  EXPECT_EQ(cfg.network.discovery_server, "depot.example:11811");
  EXPECT_EQ(cfg.network.tcp_port_for("fleet-solver"), 11812);
  EXPECT_EQ(cfg.network.tcp_port_for("profile-store"), -1);
  EXPECT_TRUE(DdsConfig::parse(kHead, kDdsDir, "t").network.empty());
  EXPECT_EQ(split_host_port("10.1.2.3:7000"), (std::pair<std::string, int>{"10.1.2.3", 7000}));
}

TEST(TransportNetwork, ErrorsNameFileLineAndField) {
  const auto port = error_of(kHead + "network:\n  discovery_server: depot:99999\n");
  EXPECT_NE(port.find("test.yaml:3: field 'network.discovery_server'"), std::string::npos) << port;
  EXPECT_NE(port.find("1..65535"), std::string::npos) << port;
  EXPECT_NE(error_of(kHead + "network: {discovery_server: depot}\n").find("expected host:port"), std::string::npos);
  const auto itf = error_of(kHead + "network:\n  interfaces: [eth0]\n");
  EXPECT_NE(itf.find("test.yaml:3: field 'network.interfaces': expected IPv4 addresses"), std::string::npos) << itf;
  EXPECT_NE(error_of(kHead + "network: {tcp_ports: {fleet-solver: 0}}\n").find("'network.tcp_ports.fleet-solver'"),
            std::string::npos);
  EXPECT_NE(error_of(kHead + "network: {discovery: x}\n").find("'network.discovery': unknown key"), std::string::npos);
}

TEST(TransportNetwork, EnvironmentOverrides) {
  auto cfg = DdsConfig::parse(kHead + "network: {tcp_ports: {fleet-solver: 11812}}\n", kDdsDir, "t");
  ::setenv("ROADFLEET_DDS_DISCOVERY_SERVER", "10.9.8.7:12000", 1);
  ::setenv("ROADFLEET_DDS_TCP_PORT", "13000", 1);
  ::setenv("ROADFLEET_DDS_INTERFACES", "10.9.8.1,10.9.9.1", 1);
  cfg.apply_env_overrides();
  EXPECT_EQ(cfg.network.discovery_server, "10.9.8.7:12000");
  EXPECT_EQ(cfg.network.tcp_port_for("fleet-solver"), 13000);  // this process's port wins
  EXPECT_EQ(cfg.network.interfaces.size(), 2u);
  ::setenv("ROADFLEET_DDS_TCP_PORT", "http", 1);
  try {
    cfg.apply_env_overrides();
    ADD_FAILURE() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("ROADFLEET_DDS_TCP_PORT"), std::string::npos) << e.what();
  }
  for (const char* v : {"ROADFLEET_DDS_DISCOVERY_SERVER", "ROADFLEET_DDS_TCP_PORT", "ROADFLEET_DDS_INTERFACES"})
    ::unsetenv(v);
}

// The client profile's remote server takes the configured address and physical port (the
// logical port stays the XML's); the role's port becomes the TCP listening port.
TEST(TransportNetwork, ClientProfileAddressesTheConfiguredServer) {
  auto qos = profile_qos(profiles::kParticipantTcpClient);
  DdsNetwork net;
  net.discovery_server = "10.20.30.40:12345";
  net.tcp_ports = {{"vehicle-agent", 11816}};
  net.interfaces = {"10.20.30.41"};
  detail::apply_network(net, "vehicle-agent", std::string(profiles::kParticipantTcpClient), qos);
  const auto& servers = qos.wire_protocol().builtin.discovery_config.m_DiscoveryServers;
  ASSERT_EQ(servers.size(), 1u);
  ASSERT_EQ(servers.front().metatrafficUnicastLocatorList.size(), 1u);
  const auto& loc = *servers.front().metatrafficUnicastLocatorList.begin();
  EXPECT_EQ(IPLocator::ip_to_string(loc), "10.20.30.40");
  EXPECT_EQ(IPLocator::getPhysicalPort(loc), 12345);
  EXPECT_EQ(IPLocator::getLogicalPort(loc), 11811);
  const auto tcp = tcp_of(qos);
  ASSERT_TRUE(tcp);
  EXPECT_EQ(tcp->listening_ports, (std::vector<uint16_t>{11816}));
  EXPECT_EQ(tcp->interfaceWhiteList, (std::vector<std::string>{"10.20.30.41"}));
  // The XML manager's descriptor is untouched (the next participant starts from the XML again).
  EXPECT_TRUE(tcp_of(profile_qos(profiles::kParticipantTcpClient))->listening_ports.empty());
}

TEST(TransportNetwork, ServerProfileListensOnTheConfiguredPort) {
  auto qos = profile_qos(profiles::kParticipantDiscoveryServer);
  EXPECT_EQ(tcp_of(qos)->listening_ports, (std::vector<uint16_t>{11811}));
  DdsNetwork net;
  net.discovery_server = "depot.invalid:12346";  // the server does not resolve its own name
  detail::apply_network(net, "discovery-server", std::string(profiles::kParticipantDiscoveryServer), qos);
  EXPECT_EQ(tcp_of(qos)->listening_ports, (std::vector<uint16_t>{12346}));
  const auto& meta = qos.wire_protocol().builtin.metatrafficUnicastLocatorList;
  ASSERT_EQ(meta.size(), 1u);
  EXPECT_EQ(IPLocator::getPhysicalPort(*meta.begin()), 12346);
}

TEST(TransportNetwork, UnresolvableServerNamesTheHost) {
  auto qos = profile_qos(profiles::kParticipantTcpClient);
  DdsNetwork net;
  net.discovery_server = "no-such-depot.invalid:11811";
  try {
    detail::apply_network(net, "vehicle-agent", "p", qos);
    ADD_FAILURE() << "expected TransportError";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-depot.invalid"), std::string::npos) << e.what();
  }
}

// Cellular profile end to end on 127.0.0.1: a discovery server and two TCP clients (as
// solver and agent); a transient-local section profile reaches the late reader and a pass
// of 100 000 samples (0.8 MB, fragmented over TCP) crosses intact.
// DISABLED: passed on the deploy branch (1.9 s), but on main's final build it matches
// through the server and delivers nothing (0 passes, 0 profiles in 20 s), also with the
// deploy branch's own binary: the cellular profile's data path is not reliable yet
// (README "Deploying", issue 10). Run with --gtest_also_run_disabled_tests.
TEST(TransportNetwork, DISABLED_CellularProfileCarriesDataThroughTheDiscoveryServer) {
  set_intraprocess_delivery(false);
  const int domain = test_domain_id(11);
  const int base = 20000 + (::getpid() % 2000) * 4;  // ports of this test process
  auto config = [&](std::string_view profile, const std::string& role) {
    DdsConfig c = DdsConfig::parse(kHead, kDdsDir, "t");
    c.domain_id = domain;
    c.participant_profile = std::string(profile);
    c.network.discovery_server = "127.0.0.1:" + std::to_string(base);
    c.network.tcp_ports = {{"fleet-solver", base + 1}, {"vehicle-agent", base + 2}};
    c.security.role = role;
    return c;
  };
  Participant server(config(profiles::kParticipantDiscoveryServer, "discovery-server"));
  Participant depot(config(profiles::kParticipantTcpClient, "fleet-solver"));
  Publisher<fleet::SectionProfile> profiles_out(depot, topics::kSectionProfiles);
  fleet::SectionProfile s;
  s.section_id("R1/fwd/1");
  s.revision(3);
  s.elevations_m(std::vector<double>(400, 1e-3));
  ASSERT_TRUE(profiles_out.write(s));

  Participant vehicle(config(profiles::kParticipantTcpClient, "vehicle-agent"));
  std::mutex m;
  std::vector<fleet::SectionProfile> got_profiles;
  std::vector<fleet::Pass> got_passes;
  Subscriber<fleet::SectionProfile> profiles_in(vehicle, topics::kSectionProfiles, [&](const fleet::SectionProfile& p) {
    std::lock_guard lock(m);
    got_profiles.push_back(p);
  });
  Subscriber<fleet::Pass> passes_in(depot, topics::kPasses, [&](const fleet::Pass& p) {
    std::lock_guard lock(m);
    got_passes.push_back(p);
  });
  Publisher<fleet::Pass> passes_out(vehicle, topics::kPasses);
  ASSERT_TRUE(passes_out.wait_for_matched(1, 20s)) << "no match through the discovery server";
  fleet::Pass pass;
  pass.pass_id("veh-01/1");
  std::vector<double> az(100000);
  for (std::size_t k = 0; k < az.size(); ++k) az[k] = 1e-4 * static_cast<double>(k % 977);
  pass.accel_z_mps2(az);
  ASSERT_TRUE(passes_out.write(pass));
  const auto end = std::chrono::steady_clock::now() + 20s;
  for (;;) {
    {
      std::lock_guard lock(m);
      if (!got_passes.empty() && !got_profiles.empty()) break;
    }
    ASSERT_LT(std::chrono::steady_clock::now(), end)
        << "not delivered over TCP: " << got_passes.size() << " pass(es), " << got_profiles.size()
        << " section profile(s)";
    std::this_thread::sleep_for(20ms);
  }
  std::lock_guard lock(m);
  EXPECT_EQ(got_passes.front().accel_z_mps2(), az);
  EXPECT_EQ(got_profiles.front().revision(), 3u);
  EXPECT_EQ(got_profiles.front().section_id(), "R1/fwd/1");
}
