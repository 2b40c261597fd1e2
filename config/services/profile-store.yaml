# profile-store service (services/profile-store). Relative paths are relative to this file.
dds_config: ../dds/dds.yaml      # DDS domain and QoS; env ROADFLEET_DDS_DOMAIN etc. override
log_level: info                  # trace|debug|info|warn|error|critical|off
health_period_s: 2               # fleet/health period
profile_store:
  service_id: profile-store-1    # fleet/health key; default: dds.yaml services.profile_store
  db_path: ../../var/profile-store.sqlite   # SQLite file (WAL); created with its directory
  roads: ""                      # road network GeoJSON: section boxes for bbox queries (optional)
  republish_on_start: true       # write every stored section/vehicle on start-up (late joiners)
