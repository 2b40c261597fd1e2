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
// v_max / 2 m -1 % to -4 %, as good as the true parameters. The wheel-hop band (about
// 2 m at these speeds) is still inside, so the parameters stay identifiable.
//
// So: parameters are searched on data band-limited at calibration_shortest_wavelength_m,
// then the consensus profile is computed with those parameters at
// profile_shortest_wavelength_m.
#include <span>

#include "roadfleet/consensus/consensus.h"
#include "roadfleet/consensus/fleet_data.h"
#include "roadfleet/inverse/band_limit.h"

namespace roadfleet {

struct FleetConsensusOptions {
  ConsensusOptions consensus{};
  /// Newmark constants, detrend and settling; its band limit is set from the speeds.
  InverseOptions inverse{};
  double grid_spacing_m = 0.05;
  double margin_m = 0.0;
  double profile_shortest_wavelength_m = kShortestWavelength_m;
  /// 0 calibrates on the profile band.
  double calibration_shortest_wavelength_m = 2.0;
};

/// Highest speed of any pass, from its chainage per sample.
double max_speed_mps(std::span<const FleetPassInput> passes);

/// The core: search on `calibration_data`, consensus profile and statistics on
/// `profile_data` (the same passes prepared with a different band limit).
ConsensusResult solve_consensus_two_band(const FleetData& profile_data, const FleetData& calibration_data,
                                         const ConsensusOptions& options);

/// Search on the calibration band, profile on the profile band. The result's search
/// statistics (generations, evaluations, stop reason) are those of the calibration.
ConsensusResult solve_fleet_consensus(std::span<const FleetPassInput> passes, const FleetConsensusOptions& options);

}  // namespace roadfleet
