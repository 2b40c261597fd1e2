#pragma once
// Private: puts the deployment's addresses and ports (DdsNetwork, dds.yaml `network`) into a
// participant QoS read from an XML profile. Only locators, ports and interface whitelists
// change; every QoS policy stays as the XML says (docs/decisions.md D21).
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <string>

#include "roadfleet/transport/config.h"

namespace roadfleet::transport::detail {

/// Applies `network` for a participant of `role` created from `profile`:
///  - interfaces: the whitelist of every UDPv4/TCPv4 user transport;
///  - discovery_server host:port: CLIENT/SUPER_CLIENT profiles send to it (address and port of
///    each remote server's locators; TCP: the physical port, the logical port stays); a SERVER
///    or BACKUP profile listens on that port (its metatraffic locators and TCP listening port);
///  - tcp port of `role` (or ROADFLEET_DDS_TCP_PORT): the TCP transports' listening port and
///    the physical port of the participant's TCP unicast locators.
/// Throws TransportError naming the profile when a host does not resolve to IPv4 or a
/// setting has nothing to apply to (e.g. a discovery server for a SIMPLE-discovery profile).
void apply_network(const DdsNetwork& network, const std::string& role, const std::string& profile,
                   eprosima::fastdds::dds::DomainParticipantQos& qos);

/// The first IPv4 address of `host` (dotted quad or a name); throws TransportError.
std::string resolve_ipv4(const std::string& host);

}  // namespace roadfleet::transport::detail
