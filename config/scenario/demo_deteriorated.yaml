# The demo road six months later (libs/scenario/include/roadfleet/scenario/scenario.h documents
# each key): the same road, profile and fleet as demo.yaml, driven again (other speeds,
# recording starts and noise: drive_seed) on a later date, with sections 3, 4 and 7 rougher
# (elevation x 1.6, and two potholes each). tools/campaign_twice.sh runs demo.yaml, then this,
# through the services and shows how each section's IRI moved.
scenario:
  road_id: R1
  road_length_m: 1000
  turn_deg: 60
  section_length_m: 100
  road_class: B
  model: half_car
  vehicles: 6
  passes_per_vehicle: 2
  reverse_passes_per_vehicle: 1
  parameter_spread: 0.10
  speed_min_mps: 12
  speed_max_mps: 25
  sample_rate_hz: 1000
  gps_rate_hz: 1
  gps_error_m: 3
  snr_power_ratio: 100
  max_start_offset_m: 150
  seed: 2026                      # same road and vehicles as demo.yaml
  start_utc_date: 2027-06-01
  drive_seed: 2027
  deteriorated_sections: [3, 4, 7]
  deterioration_factor: 1.6
  potholes_per_section: 2
  pothole_depth_m: 0.01
