# Cellular deployment (README "Deploying"): vehicles on mobile data behind carrier NAT, the depot
# on a public address. Discovery through the depot's discovery-server, everything over TCP;
# vehicles connect out to the depot, the depot's participants listen on the ports below.
# The same file serves depot and vehicles; the layout is the repository's (/opt/roadfleet).
dds:
  domain_id: 42
  participant_profile: rf_participant_tcp_client     # discovery-server.yaml picks the SERVER profile
  qos_file: ../../../config/dds/qos_profiles.xml
network:
  # The depot's discovery server as vehicles reach it (its public name or address);
  # ROADFLEET_DDS_DISCOVERY_SERVER overrides it, e.g. in the systemd unit's environment file.
  discovery_server: depot.example.net:11811
  # TCP listening port per role (ROADFLEET_DDS_TCP_PORT overrides for one process). The depot's
  # firewall opens 11811-11814; vehicles listen on 11816 but are only ever reached over the
  # connection they opened.
  tcp_ports:
    fleet-solver: 11812
    profile-store: 11813
    fleet-web: 11814
    fleetctl: 11815
    vehicle-agent: 11816
security:
  enabled: false                   # true in production (authenticated, encrypted over the internet)
  dir: /etc/roadfleet/security
services:
  fleet_solver: fleet-solver-1
  profile_store: profile-store-1
  fleetctl: fleetctl
