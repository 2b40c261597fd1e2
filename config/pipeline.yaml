# roadfleet section pipeline (fleetctl solve, fleet-solver). Every key is optional; the
# values below are the defaults. Unknown keys are an error.

grid_spacing_m: 0.05          # consensus / profile grid along the road
section_margin_m: 20.0        # each section solved on [start - margin, end + margin]; reported on [start, end]
min_coverage_margin_m: 2.0    # a pass must cover the section plus this on each side (after settling, both axles)
road_end_allowance_m: 15.0    # at a road's ends: to within this of the end; solved on what the passes cover
min_distinct_vehicles: 3      # fewer distinct (uncalibrated) vehicles: section not solved
junction_tolerance_m: 5.0     # road ends closer than this are a junction (geo/map_matching.h continue_through_junctions)
junction_continuation_m: 60.0 # a pass keeps this much of its record beyond a junction for the sections on both sides (0: off)
shortest_wavelength_m: 1.0    # band limit of the measured signals: cut-off = max speed / this (inverse/band_limit.h)
profile_band_min_snr: 3.0     # ... sections of known half-cars: lengthened (1.5, 2 m) until the passes' median band SNR reaches this (D28; 0: off)
subtract_noise_power: true    # ... and their fleet profiles net of the power the passes' sensor noise adds, octave by octave (signal/noise_power.h, D44)
sprung_mass_pass_power: true  # sprung-mass fleet profiles scaled, octave by octave, to their passes' median power net of their noise (signal/noise_power.h, D45)
half_car_pass_power:          # estimated half-cars: the fleet profile moves toward that power as the noise's share s of its IRI grows (D47)
  noise_share_from: 0.2       # ... not at all for s <= this (>= 1: off)
  noise_share_to: 0.4         # ... fully for s >= this, linearly between
calibration_shortest_wavelength_m: 1.5  # vehicle parameters searched on >= 1.5 m only: no noise bias (consensus/fleet_consensus.h)
vehicle_shift_min_band_snr: 50   # half-car search also shifts each vehicle's profiles along the road where the passes are this clean (D27)
calibration_space_band_margin: 1.5  # half-car search cuts the calibration band in space on the grid, the time band limit this much wider: every pass compares the same band whatever its speed (D32, default since D39; 0: off)
calibration_longest_wavelength_m: 50  # ... and high-passed at this wavelength: integration drift is not disagreement (D32; 0: off)
calibration_end_trim_m: 10            # ... and not compared this close to the grid's ends (D32)
calibration_band_edges_m: []          # ... and J averaged over the bands between these wavelengths, each normalised by its own power (D34) ...
calibration_bands_min_vehicles: 6     # ... where the section has this many vehicles and its passes' band SNR at 1 m is >= 3
calibration_refine_min_band_snr: 0   # 50: half-car search continued on the 1 m band where the passes are this clean (D22); off: on held-out seeds it helps mixed fleets, hurts near-nominal ones (again on 551-580 with D41: main 1.2 / 5.7 % -> 2.7 / 8.7 %)
newmark_gamma: 0.6            # inverse's Newmark gamma (beta from it, Eq. 10; D2): 0.6 forgets the unknown start; 0.52 / 0.55 on seen seeds 551-562: p90 7.8 / 7.6 % against 7.3 % (D43)
settle_time_s: 0.3            # leading inverse samples discarded (unknown initial state)
drift_cutoff_wavelength_m: 100.0  # remove_drift high-pass: gain 0.9999 at 30 m, keeps the IRI band 1.3-30 m
# Half-car wheelbase D1 + D2, first found of: known vehicle (vehicles.yaml), wheelbase_m
# below, the pass file's `# wheelbase_m=` header, the estimate from the data
# (wheelbase_estimate), default_wheelbase_m (pipeline/wheelbase.h).
default_wheelbase_m: 4.75     # Table 1
wheelbase_m: {}               # per vehicle_id, e.g. {veh-01: 4.6}
fast_path: true               # sections whose vehicles are all calibrated: direct inverse + mean, no search
min_fast_path_passes: 3       # ... from at least this many passes
max_disagreement: 0.3         # half-car consensus J above this: passes disagree, section flagged (inconsistent_passes), not published
calibration_merge: running_mean   # running_mean | latest
calibrate_sections: 2         # consensus sections after which a vehicle counts as calibrated
search_from_estimates: true   # half-car search also starts from a vehicle's earlier estimate, keeps the lower cost; an estimate costing > 2 x the cost found is replaced, not averaged (D36)
reregistration_rounds: 0      # half-car: passes registered again with the parameters found and the search continued, while J improves (D36; off: p90 and SNR 10 worse)
threads: 1                    # consensus objective threads (0 = all cores)
interval_min_vehicles: 5      # sections with a profile from fewer distinct vehicles are flagged few_vehicles
max_relative_interval_width: 0.5  # sections whose 90 % IRI interval is wider than this x IRI are flagged wide_interval

iri_interval:                 # 90 % interval on every section's IRI (pipeline/iri_interval.h, docs/decisions.md D18)
  enabled: true
  level: 0.90
  replicates: 200             # cluster bootstrap over vehicles (their passes with them), GNSS datum included
  model_error_low: 0.08       # fleet-common error the bootstrap cannot see, fraction of the IRI, below ...
  model_error_high: 0.12      # ... and above the estimate; from the campaign matrix's tuning seeds only
  seed: 1

wheelbase_estimate:           # rear axle = front axle's road one wheelbase later (pipeline/wheelbase_estimate.h)
  enabled: true               # estimate when nothing gives the wheelbase; check given ones against it
  min_wheelbase_m: 1.5        # lag search range
  max_wheelbase_m: 12.0
  min_wavelength_m: 2.0       # band of the correlated axle slope profiles
  max_wavelength_m: 15.0
  grid_spacing_m: 0.05
  shortest_wavelength_m: 1.0  # band limit before the inverse: max speed / this
  iterations: 3               # inverse re-run at the latest estimate
  window_m: 100.0             # windows for the spread
  min_correlation: 0.3        # a pass estimate below this peak correlation is not used
  min_distance_m: 60.0        # nor one from a shorter pass
  disagreement: 0.05          # warn when a given wheelbase differs from the estimate by more
  fleet_check: true           # estimated wheelbases checked against the other vehicles' road (pipeline/fleet_wheelbase.h, D37): corrected, then confirmed at the correction or put back
  fleet_min_correction: 0.01  # ... corrected when the fleet's correction is valid and exceeds this fraction of the wheelbase
  fleet_confirm_tolerance: 0.05  # ... kept when measured again at the correction within this fraction, else put back
  fleet_resolve_correction: 0.05  # fleet-solver: a change beyond this fraction also solves the vehicle's sections solved before again
  fleet_agreement_m: 0.25     # lags agree within max(this, |correction| / 4) of their median; at least two and most must

map_matching:
  max_lateral_m: 15.0
  min_fixes: 5
  min_progress_m: 20.0
  off_road_fixes_to_split: 3
  outlier_sigmas: 3.0
  lateral_outlier_sigmas: 4.0
  min_sigma_m: 0.5
  speed_error_mps: 0.1        # std of the fixes' speeds; their random walk is smoothed against the positions (0: off)
  fit_speed_scale: false
  max_speed_scale_error: 0.1

alignment:                    # cross-correlation registration of the passes (pipeline/alignment.h)
  enabled: true
  max_lag_m: 10.0
  far_max_lag_m: 25.0         # passes that correlate worse than the median are searched again in +- this (section_alignment.h step 2b; 0: off)
  min_wavelength_m: 1.0
  max_wavelength_m: 30.0
  coarse_min_wavelength_m: 0.0   # 8: first registered in 8-60 m, where a pass inverted with parameters far from its vehicle's still has the road's shape; then 1-30 m within +-fine_max_lag_m of that (D48; 0: off)
  coarse_max_wavelength_m: 60.0
  fine_max_lag_m: 3.0
  iterations: 2               # 1: against the reference pass; more: against the mean of the aligned passes
  window_m: 25.0              # then a residual offset varying along the pass, from windows of this length (0: off)
  window_step_m: 8.0
  window_max_lag_m: 1.5
  window_min_correlation: 0.6
  reference_candidates: 4     # round 1's reference: of the longest segments of this many vehicles, the one the others agree with best (D38; 1: the longest)

consensus:
  # The fleet's nominal vehicle, where the search starts (vehicle YAML names). Default:
  # the paper's Table 1 truck / Figure 3 sprung mass (vehicle/reference_vehicles.h).
  half_car_initial: {ms_kg: 16200, Is_kgm2: 93457, mu1_kg: 700, mu2_kg: 1100,
                     Ks1_N_per_m: 4.0e5, Ks2_N_per_m: 1.0e6, Cs1_Ns_per_m: 1.0e4, Cs2_Ns_per_m: 2.0e4,
                     Kt1_N_per_m: 1.75e6, Kt2_N_per_m: 3.5e6, D1_m: 2.375, D2_m: 2.375}
  sprung_initial: {m_kg: 15000, k_N_per_m: 3.5e6}
  # Each uncalibrated half-car starts at whichever of these (or half_car_initial) the data
  # agree with best: a car is far from a truck (vehicle/reference_vehicles.h: car, van, bus).
  half_car_start_templates:
    - {ms_kg: 1400, Is_kgm2: 2464, mu1_kg: 80, mu2_kg: 70, Ks1_N_per_m: 4.72e4, Ks2_N_per_m: 3.80e4,
       Cs1_Ns_per_m: 3760, Cs2_Ns_per_m: 2790, Kt1_N_per_m: 4.0e5, Kt2_N_per_m: 4.0e5, D1_m: 1.1, D2_m: 1.6}
    - {ms_kg: 2500, Is_kgm2: 7600, mu1_kg: 110, mu2_kg: 150, Ks1_N_per_m: 1.205e5, Ks2_N_per_m: 1.155e5,
       Cs1_Ns_per_m: 7670, Cs2_Ns_per_m: 6900, Kt1_N_per_m: 5.0e5, Kt2_N_per_m: 5.0e5, D1_m: 1.6, D2_m: 1.9}
    - {ms_kg: 12000, Is_kgm2: 103680, mu1_kg: 600, mu2_kg: 1000, Ks1_N_per_m: 2.729e5, Ks2_N_per_m: 4.804e5,
       Cs1_Ns_per_m: 18100, Cs2_Ns_per_m: 29400, Kt1_N_per_m: 1.6e6, Kt2_N_per_m: 3.2e6, D1_m: 3.6, D2_m: 2.4}
  # After the search, every searched half-car's wheels (unsprung masses, tyres) go back to
  # their start with the body as found, and the search runs again; the lower cost is kept
  # (consensus.h, D40; false: one search).
  half_car_wheel_restart: true
  mode: improved              # improved | paper
  refine: levenberg_marquardt # levenberg_marquardt | nelder_mead | none
  refine_max_iterations: 100
  # The refine pays plausibility_weight x P x (log of how far outside) for each figure of a
  # vehicle outside these ranges of road vehicles (vehicle/plausible_half_car.h, D31; 0: off).
  plausibility_weight: 1.0
  plausible_ranges: {suspension_frequency_hz: [0.6, 4.0], wheel_hop_frequency_hz: [4.0, 30.0],
                     damping_ratio: [0.03, 2.0], static_tyre_deflection_m: [0.005, 0.12],
                     unsprung_mass_ratio: [0.03, 0.6], pitch_dynamic_index: [0.2, 5.0]}
  # The search takes the spread the passes' sensor noise alone would make off the fleet's
  # disagreement (consensus/noise_twin.h, D32).
  subtract_noise_spread: true
  improved_ce_generations: 0
  improved_ce_population: 100
  detrend: linear             # linear | mean (per-profile detrend in the objective)
  cross_entropy_population: 500
  cross_entropy_generations: 1000
  seed: 1

iri:                          # Sayers / ASTM E1926
  speed_mps: 22.2222222222
  initial_slope_length_m: 11.0
  smoothing: astm             # astm | reference_sample_mean | none
  moving_average_base_m: 0.25
