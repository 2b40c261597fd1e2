# roadfleet DDS configuration (read by every service and fleetctl; see libs/transport config.h).
# Environment overrides: ROADFLEET_DDS_DOMAIN, ROADFLEET_DDS_PROFILE, ROADFLEET_DDS_QOS_FILE,
# ROADFLEET_DDS_INTERFACES, ROADFLEET_DDS_DISCOVERY_SERVER, ROADFLEET_DDS_TCP_PORT (network below).
dds:
  domain_id: 42                                  # 0..232; tests use pid % 230
  # rf_participant_udp_loopback (UDP on 127.0.0.1 only; default, Cyclone-compatible) or
  # rf_participant_shm_udp (16 MiB shared memory + UDP discovery; same host, same user), or
  # rf_participant_shm_only (shared memory only, unfragmented 1 MB passes; fastest).
  # Across machines (README "Deploying", deploy/config/{lan,cellular}):
  # rf_participant_udp_lan (UDP on every interface, multicast discovery), or
  # rf_participant_tcp_client (cellular: TCP, discovery client of the depot's discovery-server,
  # which itself runs rf_participant_discovery_server).
  # Every participant of a domain must use the same one (the server its own).
  participant_profile: rf_participant_udp_loopback
  qos_file: qos_profiles.xml                     # relative to this file
# DDS Security (PKI-DH, Access-Permissions, AES-GCM-GMAC; docs/topics.md "Security"): off by
# default. `dir` holds what tools/security/make_certs.sh DIR made; each program authenticates
# with its role's certificate. Environment overrides: ROADFLEET_DDS_SECURITY=1|0,
# ROADFLEET_DDS_SECURITY_DIR, ROADFLEET_DDS_SECURITY_ROLE (e.g. fleetctl-admin for resolve).
# Across machines only: where participants listen and find each other (libs/transport config.h
# DdsNetwork). Loopback and shared-memory profiles need none of it.
# network:
#   interfaces: [192.168.10.5]            # whitelist of the UDP/TCP transports; default: every interface
#   discovery_server: depot.example:11811 # cellular: the depot's discovery server (host:port)
#   tcp_ports: {fleet-solver: 11812, profile-store: 11813, fleet-web: 11814, fleetctl: 11815,
#               vehicle-agent: 11816}     # cellular: each participant's TCP listening port, by role
security:
  enabled: false
  dir: ../../var/security                        # relative to this file
services:
  fleet_solver: fleet-solver-1
  profile_store: profile-store-1
  fleetctl: fleetctl
