# roadfleet DDS configuration (read by every service and fleetctl; see libs/transport config.h).
# Environment overrides: ROADFLEET_DDS_DOMAIN, ROADFLEET_DDS_PROFILE, ROADFLEET_DDS_QOS_FILE.
dds:
  domain_id: 42                                  # 0..232; tests use pid % 230
  # rf_participant_udp_loopback (UDP on 127.0.0.1 only; default, Cyclone-compatible) or
  # rf_participant_shm_udp (16 MiB shared memory + UDP discovery; same host, same user), or
  # rf_participant_shm_only (shared memory only, unfragmented 1 MB passes; fastest).
  # Every participant of a domain must use the same one.
  participant_profile: rf_participant_udp_loopback
  qos_file: qos_profiles.xml                     # relative to this file
# DDS Security (PKI-DH, Access-Permissions, AES-GCM-GMAC; docs/topics.md "Security"): off by
# default. `dir` holds what tools/security/make_certs.sh DIR made; each program authenticates
# with its role's certificate. Environment overrides: ROADFLEET_DDS_SECURITY=1|0,
# ROADFLEET_DDS_SECURITY_DIR, ROADFLEET_DDS_SECURITY_ROLE (e.g. fleetctl-admin for resolve).
security:
  enabled: false
  dir: ../../var/security                        # relative to this file
services:
  fleet_solver: fleet-solver-1
  profile_store: profile-store-1
  fleetctl: fleetctl
