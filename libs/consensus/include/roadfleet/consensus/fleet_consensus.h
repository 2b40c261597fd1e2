#pragma once
// Fleet consensus from map-matched passes, calibrating on the band where the sensors
// can be trusted.
//
// With sensor noise the spread objective is biased: the inverse amplifies noise by
// parameter-dependent factors (the sprung mass's m/k multiplies the noisy acceleration;
// the half-car's mu/Kt and Is/(L Kt) multiply its second derivatives), so the search
// prefers parameters that damp the noise over those that fit the road. Measured on the
// Table 4 fleet at SNR 100 (12-25 m/s, class B road, start near nominal): calibrating on
// profiles band-limited at v_max / 1 m gives IRI errors of +27 % to +31 %; at
// v_max / 2 m -1 % to -4 %. Too long a calibration band loses what identifies the axle
// groups (noise-free, the 1 km pipeline scenario: IRI error 0.8 % calibrated at 1 m,
// 3.0 % at 2 m). The default 1.5 m keeps the wheel hop (about 9 Hz, 1.3 m at 12 m/s) of
// every pass in: on that scenario at SNR 100 the median IRI error over four seeds is
// 1.7-3.4 % (2.0 m: 3.4-5.5 %), at SNR 10 1.9 % (2.0 m: 13.2 %).
//
// So: parameters are searched on data band-limited at calibration_shortest_wavelength_m,
// then the consensus profile is computed with those parameters at
// profile_shortest_wavelength_m.
//
// Noise-adaptive refinement (docs/decisions.md D22; off by default, see there). Where the sensors are clean, the
// calibration band is too long: the 1.5 m band leaves the search a shallow valley along
// which every vehicle's unsprung mass and tyre stiffness grow together (wheel hop kept,
// the tyre-deflection term of Eq. 31 shrunk), and a search from the templates settles
// there with the profiles' 1-3 m content damped. Measured on the campaign matrix's tuning
// seeds (mixed fleets, SNR 100-1000): every half-car's ln(Kt/ms) +0.2 to +0.9 above
// the truth, IRI 5-10 % low, while a search started at the true parameters ends at a lower
// J on the same band. Continuing the search on the profile band (1 m) from the
// calibration result leaves that valley (tuning seeds with SNR >= 30 and >= 6 vehicles:
// IRI bias -4.4 % -> -0.9 %), but with noisy sensors the 1 m band is what biases the
// search (SNR 10: +25 % to +680 %). So the refinement runs only where the passes' own
// spectra say the band's short end is clean: the median over passes of band_snr
// (inverse/noise_floor.h) at wavelengths [1, 1.2] x profile_shortest_wavelength_m, at
// each pass's median speed, is at least refine_min_band_snr. On the tuning seeds that
// median is about 1 at SNR 10, 10-30 where refining hurt (SNR 100, class B, Table 4
// fleet), 70-100 where it helped (SNR 100, class A, mixed) and ~1000 at SNR 300-1000.
#include <span>

#include "roadfleet/consensus/consensus.h"
#include "roadfleet/consensus/fleet_data.h"
#include "roadfleet/inverse/band_limit.h"
#include "roadfleet/inverse/noise_floor.h"

namespace roadfleet {

/// Default shortest wavelength of the calibration band (see above).
inline constexpr double kCalibrationShortestWavelength_m = 1.5;
/// Band SNR above which the search continues on the profile band when switched on (see
/// above); off by default (0), as measured on the held-out seeds (docs/decisions.md D22).
inline constexpr double kRefineMinBandSnr = 50.0;

struct FleetConsensusOptions {
  ConsensusOptions consensus{};
  /// Newmark constants, detrend and settling; its band limit is set from the speeds.
  InverseOptions inverse{};
  double grid_spacing_m = 0.05;
  double margin_m = 0.0;
  double profile_shortest_wavelength_m = kShortestWavelength_m;
  /// 0 calibrates on the profile band. Equal to profile_shortest_wavelength_m (as the
  /// noise-adapted profile band can be), an improved half-car still calibrates with the
  /// calibration's terms below (noise twin, cut in space, high-pass, end trim; D41).
  double calibration_shortest_wavelength_m = kCalibrationShortestWavelength_m;
  /// Half-car, improved mode: continue the search on the profile band when the passes'
  /// median band SNR there (median_band_snr) is at least this; 0 (default): never.
  double refine_min_band_snr = 0.0;
  /// Half-car, improved mode: the search moves each vehicle's profiles along the road
  /// (ConsensusOptions::search_vehicle_shift, consensus.h) only where the passes' median
  /// band SNR on the profile band is at least this: with noisy sensors the shift is one
  /// more freedom for the noise (tuning seeds at recorder SNR 10, band SNR 0.4-62: IRI
  /// bias -5 % -> -18 % and +9 %). 0: wherever search_vehicle_shift is set.
  double shift_min_band_snr = kRefineMinBandSnr;
  /// > 0 (improved half-car): the calibration band is cut on the grid, in space, at
  /// calibration_shortest_wavelength_m (FleetObjectiveOptions::profile_lowpass_wavelength_m),
  /// and the measured signals' time band limit for it sits this factor higher, so that it
  /// does not cut into that band at any pass's speed. 0: the time band limit alone, which
  /// leaves a slow pass wavelengths a fast one has lost; the search then damps the short
  /// band of every vehicle alike to make them agree (a mixed fleet, noise-free, exact
  /// chainage and wheelbases: IRI -3.6 % with the time band alone, -0.6 % cut in space; D39).
  double calibration_space_band_margin = 1.5;
  /// Improved half-car: the search compares the profiles above this wavelength only and
  /// not within calibration_end_trim_m of the ends (FleetObjectiveOptions; 0: all of it).
  double calibration_longest_wavelength_m = 50.0;
  double calibration_end_trim_m = 10.0;
  /// Improved half-car: J averaged over the bands between these wavelengths, each band
  /// normalised by its own power (FleetObjectiveOptions::band_edges_m; empty: one band),
  /// where the section has at least calibration_bands_min_vehicles vehicles and its passes'
  /// median band SNR at 1 m is at least kCleanBandMinSnr. Why the gate: per band, a gain
  /// common to all vehicles no longer lowers J, so only the differences between the
  /// vehicles' dynamics fix it; with 3-4 vehicles, or passes mostly noise at short
  /// wavelengths (recorder SNR 10: band SNR 0.4-2.5, D28), that left fleets amplified
  /// (seeds 281-310: S286, 4 vehicles, +1 -> +52 %; S306, SNR 10, +6 -> +19 %; D34).
  std::vector<double> calibration_band_edges_m;
  std::size_t calibration_bands_min_vehicles = 6;
  /// Speed that sets the band limits (cut-off = kBandLimitSpeedMargin x speed / shortest
  /// wavelength); 0: the passes' highest speed from their chainage (max_speed_mps).
  double max_speed_mps = 0.0;
};

/// The band limit's cut-off sits this much above the highest speed's, so the shortest
/// wavelength is kept at every speed a pass reaches between its GPS fixes.
inline constexpr double kBandLimitSpeedMargin = 1.05;

/// Highest speed of any pass, from its chainage per sample.
double max_speed_mps(std::span<const FleetPassInput> passes);

/// How the passes are prepared for the band of `shortest_wavelength_m` (one of the two
/// above): the options' inverse, grid and margin, the band limit from the speed.
FleetDataOptions fleet_data_options(std::span<const FleetPassInput> passes, const FleetConsensusOptions& options,
                                    double shortest_wavelength_m);

/// Median over the passes of band_snr (noise_floor.h) of the body acceleration at
/// wavelengths [shortest_wavelength_m, 1.2 x shortest_wavelength_m], each pass at its
/// median speed; passes too short or too slow for the band are left out. NaN if none is left.
double median_band_snr(std::span<const FleetPassInput> passes, double shortest_wavelength_m);

/// The shortest wavelength of the profile band for these passes, from their own noise
/// floor: the shortest of kShortestWavelengthCandidates_m (inverse/noise_floor.h) at or
/// above `shortest_wavelength_m` whose median_band_snr is at least `min_band_snr`, the
/// longest candidate if none is; `shortest_wavelength_m` itself where the band SNR cannot
/// be read (NaN) or `min_band_snr` is 0.
//
// Why: the inverse amplifies the sensors' white noise at short wavelengths, and a profile
// band that keeps the noise adds it to the roughness. Measured on the campaign matrix's
// tuning seeds at recorder SNR 10 with the true vehicles given (docs/decisions.md D28):
// IRI +16 % and +9 % on class A/B roads at the 1 m band, +2 % and +0 % at 1.5 m, -11 % and
// -7 % at 2 m; and the fast path's spread J there exceeded max_disagreement, so no section
// was published. The sections' median band SNR at 1 m was 0.4-2.5 at recorder SNR 10 and
// 6-2700 at SNR 100-300 (half-cars, tuning seeds S1, S3, S4, S7, S9, S11, S12), so
// kCleanBandMinSnr (3, the single pass's criterion, fleetctl invert) separates them. At
// 1.5 m those SNR 10 sections read 7-36: the band stops there.
double noise_adapted_shortest_wavelength_m(std::span<const FleetPassInput> passes, double shortest_wavelength_m,
                                           double min_band_snr);

/// The core: search on `calibration_data`, consensus profile and statistics on
/// `profile_data` (the same passes prepared with a different band limit); calibration_twin:
/// the noise twin of `calibration_data` for the search (solve_consensus); profile_twin: that
/// of `profile_data`, for the result's noise_corrected_objective.
ConsensusResult solve_consensus_two_band(const FleetData& profile_data, const FleetData& calibration_data,
                                         const ConsensusOptions& options,
                                         const FleetData* calibration_twin = nullptr,
                                         const FleetData* profile_twin = nullptr);

/// Search on the calibration band (then, if the passes are clean enough, on the profile
/// band from there), profile on the profile band. The result's search statistics
/// (generations, evaluations, stop reason) are those of the whole search.
ConsensusResult solve_fleet_consensus(std::span<const FleetPassInput> passes, const FleetConsensusOptions& options);

}  // namespace roadfleet
