#pragma once
// Settings of the section pipeline (fleetctl solve and the fleet-solver service):
// map matching, cutting passes into sections, alignment, inverse band limit, the fleet
// consensus, drift removal and IRI. config/pipeline.yaml documents every key with its
// default; load_pipeline_config reads that file (every key optional, unknown keys are
// errors naming the file and key).
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>

#include <yaml-cpp/yaml.h>

#include "roadfleet/consensus/consensus.h"
#include "roadfleet/consensus/fleet_consensus.h"
#include "roadfleet/geo/map_matching.h"
#include "roadfleet/pipeline/alignment.h"
#include "roadfleet/pipeline/iri_interval.h"
#include "roadfleet/pipeline/wheelbase_estimate.h"
#include "roadfleet/inverse/band_limit.h"
#include "roadfleet/inverse/drift_removal.h"
#include "roadfleet/roughness/iri.h"
#include "roadfleet/roughness/iso8608_class.h"

namespace roadfleet {

/// How far an estimated half-car fleet profile moves toward its passes' median power
/// (signal/noise_power.h match_pass_power, PassPowerOptions::weight) by the share s of its
/// IRI that its passes' sensor noise makes (iri_noise over iri_with_noise, through the noise
/// twins): weight 0 for s <= noise_share_from, 1 for s >= noise_share_to, linear between.
struct PassPowerRamp {
  double noise_share_from = 0.2;
  double noise_share_to = 0.4;
  double weight(double noise_share) const {
    if (!(noise_share > noise_share_from)) return 0.0;
    if (noise_share >= noise_share_to) return 1.0;
    return (noise_share - noise_share_from) / (noise_share_to - noise_share_from);
  }
};

/// Registration of each pass segment's profile against a reference before the consensus
/// (GPS chainage of different passes disagrees by metres; see alignment.h).
struct AlignmentOptions {
  bool enabled = true;
  double max_lag_m = 10.0;          ///< search window +- this
  /// > max_lag_m: the passes that correlate worse than the fleet's median (or have no peak)
  /// are searched again in +- this and take a peak there that correlates at least as well
  /// as the fleet's median (section_alignment.h step 2b); 0: off.
  double far_max_lag_m = 25.0;
  double min_wavelength_m = 1.0;    ///< band of the correlated profiles
  double max_wavelength_m = 30.0;
  /// > 0: the passes are first registered in the band coarse_min..coarse_max_wavelength_m
  /// (max_lag_m, far_max_lag_m as above), then in min..max_wavelength_m within
  /// +-fine_max_lag_m of that (section_alignment.h, D48); 0: one band only.
  double coarse_min_wavelength_m = 0.0;
  double coarse_max_wavelength_m = 60.0;
  double fine_max_lag_m = 3.0;
  /// Refinement rounds: round 1 aligns to the reference pass, later rounds to the mean of
  /// the aligned passes.
  int iterations = 2;
  /// Round 1's reference pass is chosen among the longest segments of this many vehicles
  /// (section_alignment.h; 1: the longest segment).
  std::size_t reference_candidates = 4;
  /// Then a chainage-varying residual offset per pass (alignment.h).
  WindowedAlignmentOptions windowed{};
};

/// How a vehicle's calibration from a new section merges with what is known (CalibrationBook).
enum class CalibrationMerge {
  /// Half-car: geometric mean of the scale-free groups (and D1/L) over the sections,
  /// weighted by section count; sprung mass: mean of m/k. Known (given) vehicles stay fixed.
  running_mean,
  latest,  ///< the latest section's values replace the previous ones
};

/// ConsensusOptions starting from the reference vehicles (vehicle/reference_vehicles.h).
ConsensusOptions nominal_consensus_options();

struct PipelineConfig {
  double grid_spacing_m = 0.05;       ///< consensus grid
  /// Each section is solved on [start - margin, end + margin] (what the passes cover of
  /// it) so the inverse's settling, the filters' edges and the alignment shifts stay
  /// outside the section; the result is reported on [start, end] only.
  double section_margin_m = 20.0;
  /// A pass segment must cover the section itself plus this much on each side.
  double min_coverage_margin_m = 2.0;
  /// Nothing lies beyond a road's ends for margins, settling or the rear axle (map
  /// matching ends spans there), so a section at a road end only needs passes that cover
  /// it to within this of the end; it is solved and reported on what they all cover.
  double road_end_allowance_m = 15.0;
  std::size_t min_distinct_vehicles = 3;
  MapMatchingOptions map_matching{};
  /// Passes that drive from one road onto the next keep their record across the
  /// junction (continue_through_junctions, map_matching.h), so the sections on both
  /// sides have margins, settling and the rear axle (YAML junction_tolerance_m,
  /// junction_continuation_m; D19).
  JunctionOptions junction{};
  /// Band limit of the measured signals: cut-off = max speed of the pass / this (band_limit.h).
  double shortest_wavelength_m = kShortestWavelength_m;
  /// A section of known half-cars has its profile band lengthened from shortest_wavelength_m until the passes'
  /// median band SNR reaches this (noise_adapted_shortest_wavelength_m,
  /// consensus/fleet_consensus.h; D28); 0: always shortest_wavelength_m.
  double profile_band_min_snr = kCleanBandMinSnr;
  /// Sections of known half-cars (vehicles.yaml): the fleet profile is reported net of the
  /// power its passes' sensor noise adds (signal/noise_power.h, with the passes' noise
  /// twins; D44). Not for estimated vehicles: their estimate damps the road by about as
  /// much as the noise adds, so the two errors cancel and one alone would not.
  bool subtract_noise_power = true;
  /// Sprung-mass sections: the fleet profile is reported scaled, octave by octave, to its
  /// passes' median power net of their noise twins' (signal/noise_power.h match_pass_power;
  /// D45). The passes' registration scatter (a few decimetres, and false peaks at SNR 30)
  /// puts their 1-10 m content out of phase, so their mean loses roughness that each pass
  /// has. Half-cars only by the noise's share (half_car_pass_power): their search registers
  /// each vehicle's profiles (a shift per vehicle), and the power of a pass inverted with
  /// estimated parameters carries their errors, which the mean averages out.
  bool sprung_mass_pass_power = true;
  /// Sections of estimated half-cars: the fleet profile moves toward its passes' median
  /// power as noise's share of its IRI grows (PassPowerRamp; D47). Where the noise is a small
  /// share the fleet mean is the better estimate (a pass's power carries its parameters'
  /// error, which the mean averages out); where it is large, the mean keeps 1/P of the
  /// noise's power and whatever the search did to damp it, and the passes' net power keeps
  /// neither. YAML `half_car_pass_power: {noise_share_from, noise_share_to}`; from >= 1: off.
  PassPowerRamp half_car_pass_power{};
  /// The consensus searches the vehicle parameters on data band-limited at max speed /
  /// this, where sensor noise does not bias them (consensus/fleet_consensus.h); 0 uses
  /// shortest_wavelength_m.
  double calibration_shortest_wavelength_m = kCalibrationShortestWavelength_m;
  /// Half-car search continued on the profile band when the passes' median band SNR
  /// is at least this (consensus/fleet_consensus.h, D22; kRefineMinBandSnr is the value
  /// measured there); 0, the default: never (it overshoots on near-nominal fleets).
  double calibration_refine_min_band_snr = FleetConsensusOptions{}.refine_min_band_snr;
  /// FleetConsensusOptions::calibration_space_band_margin (0: the time band limit alone).
  double calibration_space_band_margin = FleetConsensusOptions{}.calibration_space_band_margin;
  /// FleetConsensusOptions::calibration_longest_wavelength_m, calibration_end_trim_m.
  double calibration_longest_wavelength_m = FleetConsensusOptions{}.calibration_longest_wavelength_m;
  double calibration_end_trim_m = FleetConsensusOptions{}.calibration_end_trim_m;
  /// FleetConsensusOptions::calibration_band_edges_m.
  std::vector<double> calibration_band_edges_m = FleetConsensusOptions{}.calibration_band_edges_m;
  std::size_t calibration_bands_min_vehicles = FleetConsensusOptions{}.calibration_bands_min_vehicles;
  /// Each vehicle's profiles shifted along the road in the half-car search where the
  /// passes' median band SNR is at least this (consensus.h search_vehicle_shift,
  /// fleet_consensus.h; D27); 0: always (consensus.search_vehicle_shift false: never).
  double vehicle_shift_min_band_snr = FleetConsensusOptions{}.shift_min_band_snr;
  double settle_time_s = 0.3;         ///< InverseOptions::settle_time_s
  /// Newmark gamma of the inverse (InverseOptions::newmark, beta from it as Eq. 10; D2).
  double newmark_gamma = InverseOptions{}.newmark.gamma;
  /// remove_drift cut-off (drift_removal.h): 100 m keeps the IRI band 1.3-30 m (gain 0.9999 at 30 m).
  double drift_cutoff_wavelength_m = kDriftCutoffWavelength_m;
  /// The search starts from the nominal vehicle of the fleet's class (YAML
  /// consensus.half_car_initial / sprung_initial); by default the paper's reference
  /// vehicles (Table 1 truck, Figure 3 sprung mass), not the far Table 4 start the
  /// paper uses to stress its search.
  ConsensusOptions consensus = nominal_consensus_options();
  AlignmentOptions alignment{};
  IriOptions iri{};
  Iso8608FitOptions iso8608{};
  /// Half-car wheelbase (D1 + D2) places the rear axle; where it comes from, in order of
  /// precedence, is resolve_wheelbase (wheelbase.h): known vehicle, `wheelbase_m` here,
  /// pass header, estimate from the data, this default (Table 1: 4.75 m).
  double default_wheelbase_m = 4.75;
  std::map<std::string, double> wheelbase_m;  ///< per vehicle_id (pipeline.yaml)
  /// Of the operator's known vehicles (vehicles.yaml), filled by add_known_vehicles
  /// (known_vehicles.h), not read from the YAML.
  std::map<std::string, double> known_wheelbase_m;
  /// Per-vehicle estimates from all of a vehicle's passes, filled by solve_offline
  /// (with_vehicle_wheelbase_estimates, wheelbase.h), not read from the YAML.
  std::map<std::string, double> estimated_wheelbase_m;
  /// Diagnosis only (campaign_matrix --truth-registration), not read from the YAML: the
  /// half-cars the passes are registered with before the search, by vehicle_id, in place of
  /// the book's or nominal parameters; the search itself is not told them.
  std::map<std::string, HalfCarParameters> registration_half_car;
  /// Diagnosis only (campaign_matrix --truth-start), not read from the YAML: a second start
  /// of the half-car search by vehicle_id (ConsensusOptions::half_car_alternative_start, in
  /// place of the book's estimate); the lower cost is kept.
  std::map<std::string, HalfCarParameters> alternative_start_half_car;
  /// Diagnosis only (the campaign matrix), not read from the YAML: every section's noise
  /// twins are put through its parameters for SectionResult::iri_noise_m_per_km, also where
  /// nothing is taken out of the profile (subtract_noise_power applies; D44).
  bool report_noise_iri = false;
  /// Wheelbase from the data (wheelbase_estimate.h): YAML `wheelbase_estimate:`.
  WheelbaseEstimateOptions wheelbase_estimate{};
  /// A section whose vehicles are all calibrated is inverted directly with the known
  /// parameters and averaged (no search), even with fewer than min_distinct_vehicles...
  bool fast_path = true;
  /// ...but from at least this many passes: one pass's chainage errs by ~0.5 m with 3 m
  /// GPS and its sensor noise is not averaged (IRI errors of 5-13 % measured).
  std::size_t min_fast_path_passes = 3;
  /// A half-car section whose consensus J (fleet_objective.h: the passes' disagreement
  /// as a fraction of the consensus profile's power) exceeds this is flagged
  /// (SectionStatus::inconsistent_passes), not published. For P passes whose independent errors
  /// have q times the road's power, J ~ q (1 - 1/P) / (1 + q / P): 0.3 is passes whose own
  /// error is a third of the road they share; consistent half-car sections measure
  /// J = 0.01-0.1, runaway consensus solves (few noisy vehicles of a mixed fleet)
  /// 0.4-3. Not applied to sprung masses, whose profiles (x + (m/k) a) disagree at long
  /// wavelengths even when right (J ~ 0.5 measured on a correct section). 0: off.
  double max_disagreement = 0.3;
  /// The 90 % interval on every section's IRI (iri_interval.h, D18); YAML `iri_interval:`.
  IriIntervalOptions iri_interval{};
  /// Sections with a profile from fewer distinct vehicles are flagged few_vehicles: a
  /// bootstrap over 3-4 vehicles has few distinct draws.
  std::size_t interval_min_vehicles = 5;
  /// Sections whose interval is wider than this times their IRI are flagged wide_interval.
  double max_relative_interval_width = 0.5;
  CalibrationMerge calibration_merge = CalibrationMerge::running_mean;
  /// A vehicle counts as calibrated (anchor / fast path) after this many consensus sections.
  std::size_t calibrate_sections = 2;
  /// Half-car consensus: a vehicle with an estimate from earlier sections, not yet
  /// calibrated, is searched from that estimate as well as from the start templates; the
  /// lower cost is kept, and an estimate under which the section's cost is more than twice
  /// the cost found is replaced in the book instead of being averaged in (consensus.h
  /// half_car_alternative_start, calibration_book.h; docs/decisions.md D36).
  bool search_from_estimates = true;
  /// Half-car consensus: the passes registered again with the parameters the search found
  /// (instead of those known before it) and the search continued from them, up to this many
  /// times while the profile band's agreement improves. 0 (default): off (D36).
  int reregistration_rounds = 0;
  /// Threads for the consensus objective (0 = hardware concurrency).
  unsigned threads = 1;
};

/// Parses the YAML mapping of config/pipeline.yaml; `source` prefixes error messages
/// (`<source>: <key.path>: <problem>`).
PipelineConfig parse_pipeline_config(const YAML::Node& node, const std::string& source);
/// Reads a file; throws std::runtime_error naming the file (and key) on any problem.
PipelineConfig load_pipeline_config(const std::filesystem::path& path);

/// The inverse's options the configuration sets (settle_time_s, newmark_gamma); the band
/// limit is each caller's.
InverseOptions inverse_options(const PipelineConfig& config);

/// Wheelbase for a half-car vehicle from the configuration alone: known vehicle, else
/// config.wheelbase_m[id], else the default (no pass header, no estimate; those are
/// resolve_wheelbase's, wheelbase.h).
double wheelbase_for(const PipelineConfig& config, const std::string& vehicle_id);

}  // namespace roadfleet
