# Depot: discovery-server (cellular only). Listens on the port of dds.yaml network.discovery_server.
dds_config: dds.yaml
log_level: info
health_period_s: 2
discovery_server:
  service_id: discovery-server-1
  participant_profile: rf_participant_discovery_server
