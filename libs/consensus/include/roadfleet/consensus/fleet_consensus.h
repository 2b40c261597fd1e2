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
#include <span>

#include "roadfleet/consensus/consensus.h"
#include "roadfleet/consensus/fleet_data.h"
#include "roadfleet/inverse/band_limit.h"

namespace roadfleet {

/// Default shortest wavelength of the calibration band (see above).
inline constexpr double kCalibrationShortestWavelength_m = 1.5;

struct FleetConsensusOptions {
  ConsensusOptions consensus{};
  /// Newmark constants, detrend and settling; its band limit is set from the speeds.
  InverseOptions inverse{};
  double grid_spacing_m = 0.05;
  double margin_m = 0.0;
  double profile_shortest_wavelength_m = kShortestWavelength_m;
  /// 0 calibrates on the profile band.
  double calibration_shortest_wavelength_m = kCalibrationShortestWavelength_m;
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

/// The core: search on `calibration_data`, consensus profile and statistics on
/// `profile_data` (the same passes prepared with a different band limit).
ConsensusResult solve_consensus_two_band(const FleetData& profile_data, const FleetData& calibration_data,
                                         const ConsensusOptions& options);

/// Search on the calibration band, profile on the profile band. The result's search
/// statistics (generations, evaluations, stop reason) are those of the calibration.
ConsensusResult solve_fleet_consensus(std::span<const FleetPassInput> passes, const FleetConsensusOptions& options);

}  // namespace roadfleet
