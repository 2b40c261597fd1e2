#pragma once
// Single source of truth for DDS topic names and the Fast DDS XML profile names loaded
// from config/dds/qos_profiles.xml. QoS lives in that XML, never in code.
#include <string_view>

namespace roadfleet::transport {

/// A topic with the XML profiles its writers and readers are created from.
struct TopicSpec {
  std::string_view name;            ///< DDS topic name (fixed; docs/topics.md)
  std::string_view writer_profile;  ///< <data_writer profile_name=...>
  std::string_view reader_profile;  ///< <data_reader profile_name=...>
};

namespace profiles {
/// UDPv4 only, loopback only (whitelist + unicast discovery on 127.0.0.1). Default;
/// required for interop with Cyclone DDS and inside containers.
inline constexpr std::string_view kParticipantUdpLoopback = "rf_participant_udp_loopback";
/// Shared memory (16 MiB segment) for data + UDP loopback for discovery. Same host only.
inline constexpr std::string_view kParticipantShmUdp = "rf_participant_shm_udp";
/// Shared memory only (discovery too), 4 MiB messages so 1 MB passes are not fragmented.
/// Same host and user only; fastest for large samples.
inline constexpr std::string_view kParticipantShmOnly = "rf_participant_shm_only";
/// Across machines on a LAN: UDPv4 on every interface, multicast SPDP discovery.
inline constexpr std::string_view kParticipantUdpLan = "rf_participant_udp_lan";
/// Across machines over cellular: discovery client of the depot's server, TCPv4.
inline constexpr std::string_view kParticipantTcpClient = "rf_participant_tcp_client";
/// The depot's discovery server (services/discovery-server), TCPv4.
inline constexpr std::string_view kParticipantDiscoveryServer = "rf_participant_discovery_server";
}  // namespace profiles

namespace topics {
/// fleet::Pass, unkeyed; reliable, keep-all, volatile, asynchronous (large samples).
inline constexpr TopicSpec kPasses{"fleet/passes", "rf_passes_writer", "rf_passes_reader"};
/// fleet::PassAck, key pass_id; reliable, volatile, keep-last 1 per pass, 10000 instances.
inline constexpr TopicSpec kPassAcks{"fleet/pass_acks", "rf_pass_acks_writer", "rf_pass_acks_reader"};
/// fleet::SectionProfile, key section_id; reliable, transient-local, keep-last 1, 20000 instances.
inline constexpr TopicSpec kSectionProfiles{"fleet/section_profiles", "rf_section_profiles_writer",
                                            "rf_section_profiles_reader"};
/// fleet::VehicleCalibration, key vehicle_id; reliable, transient-local, keep-last 1, 5000 instances.
inline constexpr TopicSpec kVehicleCalibrations{"fleet/vehicle_calibrations", "rf_vehicle_calibrations_writer",
                                                "rf_vehicle_calibrations_reader"};
/// fleet::Query, unkeyed; reliable, volatile, keep-last 64.
inline constexpr TopicSpec kQueries{"fleet/queries", "rf_queries_writer", "rf_queries_reader"};
/// fleet::Query, unkeyed, admin commands (resolve) to the fleet-solver; same QoS as fleet/queries.
/// Its own topic so that DDS Security access control can grant read queries without admin
/// commands (role fleetctl vs fleetctl-admin). Replies come on fleet/query_replies.
inline constexpr TopicSpec kAdminQueries{"fleet/admin_queries", "rf_admin_queries_writer", "rf_admin_queries_reader"};
/// fleet::QueryReply, unkeyed; reliable, volatile, keep-last 64, asynchronous (large replies).
inline constexpr TopicSpec kQueryReplies{"fleet/query_replies", "rf_query_replies_writer",
                                         "rf_query_replies_reader"};
/// fleet::Health, key service_id; reliable, transient-local, keep-last 1, 1000 instances.
inline constexpr TopicSpec kHealth{"fleet/health", "rf_health_writer", "rf_health_reader"};
}  // namespace topics

}  // namespace roadfleet::transport
