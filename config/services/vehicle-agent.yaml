# vehicle-agent service (services/vehicle-agent). Relative paths are relative to this file.
dds_config: ../dds/dds.yaml      # DDS domain and QoS; env ROADFLEET_DDS_DOMAIN etc. override
log_level: info
health_period_s: 2
vehicle_agent:
  service_id: vehicle-agent-{vehicle_id}   # fleet/health key and Pass.agent_id
  vehicle_id: veh-01             # --vehicle-id overrides; empty: every pass of the source
  wheelbase_m: 0                 # this vehicle's half-car D1 + D2 (m), sent with every pass; 0: unknown (--wheelbase-m)
  source: simulate               # fleet-pass/1 file or directory, or `simulate`; --source overrides
  scenario: ../scenario/demo.yaml  # for source `simulate` (libs/scenario); --scenario overrides
  spool: ../../var/vehicle-agent-{vehicle_id}.sqlite   # unacked passes (WAL); --spool overrides
  realtime: false                # publish each pass only after its recording duration (--realtime)
  exit_when_done: false          # exit when the source is exhausted and all acked (--exit-when-done)
  max_chunk_samples: 60000       # passes longer than this are sent in chunks (60 s at 1 kHz)
  resend_interval_s: 30          # resend a pass still unacked after this long
  spool_limit_mb: 0              # unacked pass data kept at most; passes beyond wait in the source (0: no limit)
