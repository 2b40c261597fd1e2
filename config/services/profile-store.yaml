# profile-store service (services/profile-store). Relative paths are relative to this file.
dds_config: ../dds/dds.yaml      # DDS domain and QoS; env ROADFLEET_DDS_DOMAIN etc. override
log_level: info                  # trace|debug|info|warn|error|critical|off
health_period_s: 2               # fleet/health period
profile_store:
  service_id: profile-store-1    # fleet/health key; default: dds.yaml services.profile_store
  db_path: ../../var/profile-store.sqlite   # SQLite file (WAL); created with its directory
  roads: ""                      # road network GeoJSON: section boxes for bbox queries (optional)
  republish_on_start: true       # write every stored section/vehicle on start-up (late joiners)
  # What the store accepts from the network (README "Hostile input and load"); beyond: rejected and counted
  max_profile_samples: 200000    # elevations_m per section
  max_vehicle_ids: 10000         # vehicle_ids per section
  max_parameters: 64             # parameters per calibration
  max_id_bytes: 256              # section_id, road_id, vehicle_id, names
  max_reply_bytes: 67108864      # 64 MiB: a larger reply (huge bbox, all sections) is refused as bad request
  max_queued: 10000              # samples waiting to be stored; beyond, the listener waits (DDS flow control)
