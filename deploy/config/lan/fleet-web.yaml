# Depot: fleet-web (behind a reverse proxy; it listens on the loopback interface only).
dds_config: dds.yaml
log_level: info
health_period_s: 2
fleet_web:
  service_id: fleet-web-1
  bind_address: 127.0.0.1          # the container overrides it with --bind 0.0.0.0 (deploy/compose.yaml)
  port: 8642
  roads: /etc/roadfleet/roads.geojson
  static_dir: ../../../services/fleet-web/web
  leaflet_dir: /usr/share/javascript/leaflet
