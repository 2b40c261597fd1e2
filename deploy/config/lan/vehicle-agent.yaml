# Vehicle: vehicle-agent (deploy/systemd/roadfleet-vehicle-agent.service). The recorder drops
# fleet-pass/1 files into `source`; the spool keeps every pass until the depot's solver acks it.
dds_config: dds.yaml
log_level: info
health_period_s: 10
vehicle_agent:
  service_id: vehicle-agent-{vehicle_id}
  vehicle_id: veh-01               # this vehicle (--vehicle-id overrides)
  source: /var/lib/roadfleet/vehicle-agent/passes
  spool: /var/lib/roadfleet/vehicle-agent/spool-{vehicle_id}.sqlite
  resend_interval_s: 30
  spool_limit_mb: 512              # unacked pass data kept on the vehicle's disk; more waits in the source
