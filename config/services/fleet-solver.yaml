# fleet-solver service (services/fleet-solver). Relative paths are relative to this file.
dds_config: ../dds/dds.yaml      # DDS domain and QoS; env ROADFLEET_DDS_DOMAIN etc. override
log_level: info                  # trace|debug|info|warn|error|critical|off
health_period_s: 2               # fleet/health period
fleet_solver:
  service_id: fleet-solver-1     # fleet/health key and PassAck.solver_id
  roads: ""                      # road network GeoJSON (required; --roads overrides)
  pipeline_config: ../pipeline.yaml   # the same pipeline settings as `fleetctl solve --config`
  vehicles: ""                   # operator-known vehicles YAML (optional; fixed calibrations)
  state_db: ../../var/fleet-solver.sqlite   # accepted passes, sections, calibrations (WAL); --state overrides
  debounce_s: 1.0                # a section is solved this long after its last new pass ...
  debounce_idle_s: 0.2           # ... or this long after the ingest went quiet (end of a campaign: no wait);
  debounce_max_s: 10             # while the ingest stays busy, at most this long after the section's first new pass
  solve_threads: 0               # sections solved at once (and passes map matched at once); 0: one per hardware thread
  max_batch_passes: 64           # passes stored in one state DB transaction (each acked after its commit)
  pass_window_days: 30           # solve from the passes of the 30 days before a section's newest (0: all);
                                 # older campaigns stay in the store's earlier revisions
  max_section_passes: 32         # a solve uses at most this many of a section's passes in the window, newest first
                                 # one per vehicle in turn (0: all); bounds a solve's memory and time (D24)
  chunk_timeout_s: 600           # partial (chunked) passes dropped after this; the agent resends
  min_rate_hz: 100               # accepted sample rates (fleet-pass/1: 100 Hz - 5 kHz)
  max_rate_hz: 5000
  max_samples: 10000000          # largest pass accepted
  # Bounds on what a broken or hostile sender can make the solver hold (README "Hostile input and load")
  max_chunk_samples: 1000000     # largest fleet/passes sample (values per array); agents send <= 60000
  max_partial_passes: 64         # chunked passes being reassembled at once; more are refused (not acked, resent)
  max_partial_passes_per_vehicle: 4
  max_partial_bytes: 268435456   # 256 MiB of chunk payload held for reassembly
  max_queued_bytes: 268435456    # chunk payload waiting for the ingest thread; beyond, DDS flow control holds the agents
  max_pending_resolves: 16       # resolve queries waiting; more are answered "busy"
  share_by: road                 # several fleet-solvers on one domain share the sections (D26): each solves the
                                 # roads ("road") or sections ("section") rendezvous hashing gives it among the live
                                 # fleet-solvers (fleet/health liveliness) and acks its share of the passes;
                                 # "none" (the default when absent): this solver solves and acks everything
  revision_sync_s: 3              # listen to the store's section revisions this long before publishing (revisions never go back)
