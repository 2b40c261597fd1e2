#pragma once
// The reported part of a section solve, from the consensus' per-pass profiles on the
// section's common grid:
//  - the section profile: mean of the detrended profiles, drift removed (remove_drift at
//    drift_cutoff_wavelength_m), on a grid of the consensus spacing covering the section,
//    or at a road end what every pass covers of it (road_end_allowance_m);
//  - the spread across profiles and each pass's aligned profile (mean of its axles for
//    half-cars) on the same grid, for plots;
//  - IRI (Sayers / ASTM E1926) of that stretch in the direction of travel;
//  - ISO 8608 class from its PSD, fitted only where the band limit left the spectrum
//    intact (below half the cut-off wavenumber 1 / shortest_wavelength_m).
#include <vector>

#include <Eigen/Core>

#include "roadfleet/consensus/consensus.h"
#include "roadfleet/pipeline/pipeline_config.h"
#include "roadfleet/pipeline/section_result.h"

namespace roadfleet {

/// Column p of a G x P(x2) profile matrix as one profile per pass (half-car: mean of its axles).
std::vector<double> pass_profile(const Eigen::MatrixXd& profiles, std::size_t pass, bool half_car);

/// Fills result's chainage_m, elevation_m, spread_m, pass_profiles_m, iri_m_per_km,
/// iso_class and gd_n0_m3 (an ISO 8608 fit problem goes to result.message). Throws
/// std::runtime_error when the passes' common stretch does not cover the section.
/// `consensus` is on the grid of spacing config.grid_spacing_m starting at consensus.grid_m[0].
/// What the passes' noise twins take out of the reported fleet profile.
enum class NoiseCorrection {
  none,
  fleet_noise_power,  ///< the twins' fleet profile's power (subtract_noise_power, D44)
  pass_power,         ///< scaled to the passes' power net of their twins' (match_pass_power, D45)
  /// toward that power by the noise's share of the IRI (PipelineConfig::half_car_pass_power, D47)
  pass_power_by_noise_share,
};

/// `noise_twin`, when given: the same parameters' profiles of the passes' noise twins
/// (consensus/noise_twin.h) on the same grid. The IRI of their fleet profile over the same
/// stretch goes to result.iri_noise_m_per_km, and the fleet profile is reported corrected
/// as `correction` says (signal/noise_power.h).
void report_section(const Section& section, const ConsensusResult& consensus, const PipelineConfig& config,
                    SectionResult& result, const ConsensusResult* noise_twin = nullptr,
                    NoiseCorrection correction = NoiseCorrection::none);

}  // namespace roadfleet
