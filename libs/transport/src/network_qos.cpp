#include "network_qos.h"

#include <arpa/inet.h>
#include <netdb.h>

#include <fastdds/rtps/transport/TCPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <memory>

#include "roadfleet/transport/participant.h"

namespace roadfleet::transport::detail {
namespace {

using eprosima::fastdds::rtps::TCPv4TransportDescriptor;
using eprosima::fastdds::rtps::UDPv4TransportDescriptor;
using eprosima::fastrtps::rtps::DiscoveryProtocol_t;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::LocatorList_t;

bool is_client(DiscoveryProtocol_t p) {
  return p == DiscoveryProtocol_t::CLIENT || p == DiscoveryProtocol_t::SUPER_CLIENT;
}
bool is_server(DiscoveryProtocol_t p) { return p == DiscoveryProtocol_t::SERVER || p == DiscoveryProtocol_t::BACKUP; }

// Port of a locator: the physical port for TCP (the logical port names the endpoint group and
// stays), the port for UDP.
bool is_tcp(const Locator_t& loc);
void set_port(Locator_t& loc, int port) {
  if (is_tcp(loc))
    IPLocator::setPhysicalPort(loc, static_cast<uint16_t>(port));
  else
    loc.port = static_cast<uint32_t>(port);
}

bool is_tcp(const Locator_t& loc) { return loc.kind == LOCATOR_KIND_TCPv4 || loc.kind == LOCATOR_KIND_TCPv6; }

LocatorList_t with_port(const LocatorList_t& list, int port, const std::string* address, bool tcp_only = false) {
  LocatorList_t out;
  for (Locator_t loc : list) {
    if (!tcp_only || is_tcp(loc)) {
      if (address) IPLocator::setIPv4(loc, *address);
      set_port(loc, port);
    }
    out.push_back(loc);
  }
  return out;
}

}  // namespace

std::string resolve_ipv4(const std::string& host) {
  addrinfo hints{};
  hints.ai_family = AF_INET;
  addrinfo* res = nullptr;
  const int rc = ::getaddrinfo(host.c_str(), nullptr, &hints, &res);
  if (rc != 0 || !res) throw TransportError("DDS network: host '" + host + "' does not resolve to IPv4: " + gai_strerror(rc));
  char buf[INET_ADDRSTRLEN] = {};
  ::inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(res->ai_addr)->sin_addr, buf, sizeof buf);
  ::freeaddrinfo(res);
  return buf;
}

void apply_network(const DdsNetwork& network, const std::string& role, const std::string& profile,
                   eprosima::fastdds::dds::DomainParticipantQos& qos) {
  auto& builtin = qos.wire_protocol().builtin;
  auto& discovery = builtin.discovery_config;
  const int tcp_port = network.tcp_port_for(role);
  int server_port = -1;
  std::string server_address;
  if (!network.discovery_server.empty()) {
    const auto [host, port] = split_host_port(network.discovery_server);
    if (is_client(discovery.discoveryProtocol)) {
      if (discovery.m_DiscoveryServers.empty())
        throw TransportError("DDS network: profile '" + profile + "' is a discovery client without servers to address");
      server_address = resolve_ipv4(host);
      for (auto& server : discovery.m_DiscoveryServers)
        server.metatrafficUnicastLocatorList = with_port(server.metatrafficUnicastLocatorList, port, &server_address);
    } else if (is_server(discovery.discoveryProtocol)) {
      server_port = port;  // listens on every interface (or the whitelist) on this port
      builtin.metatrafficUnicastLocatorList = with_port(builtin.metatrafficUnicastLocatorList, port, nullptr);
    }
    // A SIMPLE-discovery profile (loopback, LAN) ignores it: one dds.yaml may serve both.
  }
  const int listen_port = server_port > 0 ? server_port : tcp_port;
  bool has_tcp = false;
  for (auto& t : qos.transport().user_transports) {
    if (auto tcp = std::dynamic_pointer_cast<TCPv4TransportDescriptor>(t)) {
      has_tcp = true;
      auto copy = std::make_shared<TCPv4TransportDescriptor>(*tcp);  // the XML manager owns the original
      if (!network.interfaces.empty()) copy->interfaceWhiteList = network.interfaces;
      if (listen_port > 0) copy->listening_ports = {static_cast<uint16_t>(listen_port)};
      t = copy;
    } else if (auto udp = std::dynamic_pointer_cast<UDPv4TransportDescriptor>(t)) {
      if (network.interfaces.empty()) continue;
      auto copy = std::make_shared<UDPv4TransportDescriptor>(*udp);
      copy->interfaceWhiteList = network.interfaces;
      t = copy;
    }
  }
  if (has_tcp && listen_port > 0) {
    // The participant's own TCP locators carry the listening port as their physical port.
    builtin.metatrafficUnicastLocatorList =
        with_port(builtin.metatrafficUnicastLocatorList, listen_port, nullptr, true);
    qos.wire_protocol().default_unicast_locator_list =
        with_port(qos.wire_protocol().default_unicast_locator_list, listen_port, nullptr, true);
  }
}

}  // namespace roadfleet::transport::detail
