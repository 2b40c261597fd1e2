# small_scenario.yaml three months later: same road, profile and fleet, other drives, section 2
# rougher (elevation x 1.8). tests/services/e2e/run_twice.sh runs both through the services.
scenario:
  road_id: R1
  road_length_m: 500
  turn_deg: 30
  section_length_m: 100
  road_class: B
  model: half_car
  vehicles: 4
  passes_per_vehicle: 1
  parameter_spread: 0.10
  speed_min_mps: 12
  speed_max_mps: 20
  sample_rate_hz: 500
  gps_rate_hz: 1
  gps_error_m: 3
  snr_power_ratio: 100
  max_start_offset_m: 20
  seed: 2026
  start_utc_date: 2027-03-01
  drive_seed: 2027
  deteriorated_sections: [2]
  deterioration_factor: 1.8
