# Campaign matrix (libs/campaign/campaign_matrix.h; tools/studies/campaign_matrix):
# randomised campaigns to judge accuracy on data the method was not tuned on. Each seed
# draws one campaign from these ranges; tune on tuning_seeds, report on heldout_seeds
# (disjoint). Intervals are [min, max]; weights need not sum to 1.
campaign_matrix:
  families: {paper_table4: 1, table1_spread30: 1, mixed: 2, sprung_mass: 0.5}
  vehicles: [3, 30]               # log-uniform integer
  passes_per_vehicle: [1, 4]      # per vehicle, uniform
  reverse_probability: 0.5        # each pass: the other direction, over the other lane
  road_classes: [A, B, C, D]      # ISO 8608
  road_length_m: [400, 800]       # R1
  turn_deg: [-90, 90]
  network_probability: 0.25       # R2 continues from R1's end; R3 branches off, undriven
  second_road_length_m: [200, 300]
  branch_road_length_m: 200
  section_length_m: 100
  speed_modes: {constant: 1, varying: 1, stop_and_go: 1}
  speed_mps: [8, 25]              # constant / varying: a band of >= min_speed_band_mps inside
  min_speed_band_mps: 4
  stop_and_go_speed_mps: [5, 25]  # no full stops
  snr_power_ratios: [10, 30, 100, 300, 1000]   # Eq. 34-35, var(A) / E^2
  sample_rates_hz: [500, 800, 1000]
  gnss_rates_hz: [1, 2, 5, 10]
  gauss_markov_probability: 0.75  # else white
  gnss_sigma_m: [0.5, 5]          # log-uniform, per horizontal coordinate
  gnss_tau_s: [1, 60]             # log-uniform
  gnss_speed_error_mps: 0.05
  tuning_seeds: [1-12]
  heldout_seeds: [101-130]
