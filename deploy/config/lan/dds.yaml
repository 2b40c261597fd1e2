# LAN deployment (README "Deploying"): depot and vehicles on one IP network (depot yard Wi-Fi,
# a site LAN or a VPN that carries multicast). UDP on every interface, multicast discovery.
# The layout is the repository's: installed under /opt/roadfleet (deploy/ and config/ side by side).
dds:
  domain_id: 42
  participant_profile: rf_participant_udp_lan
  qos_file: ../../../config/dds/qos_profiles.xml
# network:
#   interfaces: [192.168.10.5]     # only this interface (ROADFLEET_DDS_INTERFACES); default: all
security:
  enabled: false                   # true in production: tools/security/make_certs.sh DIR
  dir: /etc/roadfleet/security
services:
  fleet_solver: fleet-solver-1
  profile_store: profile-store-1
  fleetctl: fleetctl
