# Depot: fleet-solver (deploy/systemd/roadfleet-fleet-solver.service, deploy/compose.yaml).
dds_config: dds.yaml
log_level: info
health_period_s: 2
fleet_solver:
  service_id: fleet-solver-1
  roads: /etc/roadfleet/roads.geojson          # the road network the depot serves
  pipeline_config: ../../../config/pipeline.yaml
  state_db: /var/lib/roadfleet/fleet-solver/fleet-solver.sqlite   # systemd StateDirectory / compose volume
