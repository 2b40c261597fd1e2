# Depot: profile-store.
dds_config: dds.yaml
log_level: info
health_period_s: 2
profile_store:
  service_id: profile-store-1
  db_path: /var/lib/roadfleet/profile-store/profile-store.sqlite
  roads: /etc/roadfleet/roads.geojson
