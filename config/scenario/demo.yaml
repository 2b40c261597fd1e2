# The demo campaign (libs/scenario/include/roadfleet/scenario/scenario.h documents each key).
scenario:
  road_id: R1
  road_length_m: 1000
  turn_deg: 60
  section_length_m: 100
  road_class: B
  model: half_car
  vehicles: 6
  passes_per_vehicle: 2
  reverse_passes_per_vehicle: 1   # and one pass each back over the other lane
  parameter_spread: 0.10
  speed_min_mps: 12
  speed_max_mps: 25
  sample_rate_hz: 1000
  gps_rate_hz: 1
  gps_error_m: 3
  snr_power_ratio: 100
  max_start_offset_m: 150
  seed: 2026
