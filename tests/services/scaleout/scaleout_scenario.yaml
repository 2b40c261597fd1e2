# Campaign of the scale-out test: the e2e road (500 m, 100 m sections, both directions),
# 4 half-cars at 500 Hz, two passes forward and one in reverse each (12 passes).
scenario:
  road_id: R1
  road_length_m: 500
  turn_deg: 30
  section_length_m: 100
  road_class: B
  model: half_car
  vehicles: 4
  passes_per_vehicle: 2
  reverse_passes_per_vehicle: 1
  parameter_spread: 0.10
  speed_min_mps: 12
  speed_max_mps: 20
  sample_rate_hz: 500
  gps_rate_hz: 1
  gps_error_m: 3
  snr_power_ratio: 100
  max_start_offset_m: 20
  seed: 2026
