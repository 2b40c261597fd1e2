# Campaign of the fault tests: the e2e road (500 m, 5 sections, the 3 inner ones fully
# covered), 4 half-cars at 500 Hz, two passes each (8 passes, ~1 MB of pass text each).
scenario:
  road_id: R1
  road_length_m: 500
  turn_deg: 30
  section_length_m: 100
  road_class: B
  model: half_car
  vehicles: 4
  passes_per_vehicle: 2
  parameter_spread: 0.10
  speed_min_mps: 12
  speed_max_mps: 20
  sample_rate_hz: 500
  gps_rate_hz: 1
  gps_error_m: 3
  snr_power_ratio: 100
  max_start_offset_m: 20
  seed: 2026
