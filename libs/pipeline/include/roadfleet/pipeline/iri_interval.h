#pragma once
// The uncertainty of a section's IRI: a 90 % interval [iri_low, iri_high] around the
// reported IRI (docs/decisions.md D18).
//
// Two parts, added in quadrature on each side:
//  1. A cluster bootstrap over the section's vehicles and passes, with the consensus
//     parameters held: each replicate draws the section's V vehicles with replacement
//     (every pass of a drawn vehicle comes along, so a vehicle's own calibration error and
//     its passes' sensor noise travel together), averages their aligned profiles (both
//     axles for half-cars), removes drift as the report does and computes the IRI of the
//     reported stretch moved by the replicate's GNSS datum: the mean of the drawn passes'
//     alignment offsets (the section's datum is the fleet's mean map-matched chainage, so
//     its error is what this mean varies by, about sigma / sqrt(N)). The bootstrap's
//     (1 - level) / 2 and (1 + level) / 2 percentiles give d_low = IRI - q_low and
//     d_high = q_high - IRI (each >= 0).
//  2. What the bootstrap cannot see: an error common to the whole fleet (a consensus
//     that damps every vehicle alike, the averaging of residual misalignment), as a
//     fraction of the IRI, m_low below and m_high above, measured on the campaign
//     matrix's tuning seeds (config/studies/campaign_matrix.yaml, tune set only).
//   iri_low = IRI - sqrt(d_low^2 + (m_low IRI)^2),  iri_high = IRI + sqrt(d_high^2 + (m_high IRI)^2)
// Deterministic: the replicates' generator is seeded from the section id and `seed`.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "roadfleet/consensus/consensus.h"
#include "roadfleet/geo/road_network.h"
#include "roadfleet/roughness/iri.h"

namespace roadfleet {

struct IriIntervalOptions {
  bool enabled = true;
  double level = 0.90;            ///< two-sided coverage aimed at
  std::size_t replicates = 200;   ///< bootstrap replicates
  /// Fleet-common error as a fraction of the IRI (part 2 above), below and above the
  /// estimate; from the tuning seeds of the campaign matrix (D18).
  double model_error_low = 0.08;
  double model_error_high = 0.12;
  std::uint64_t seed = 1;
};

struct IriInterval {
  double low_m_per_km = std::numeric_limits<double>::quiet_NaN();
  double high_m_per_km = std::numeric_limits<double>::quiet_NaN();
  /// The bootstrap percentiles alone (part 1), for studies of the interval.
  double bootstrap_low_m_per_km = std::numeric_limits<double>::quiet_NaN();
  double bootstrap_high_m_per_km = std::numeric_limits<double>::quiet_NaN();
  std::size_t replicates = 0;
};

/// Everything the bootstrap needs of one solved section.
struct IriIntervalInput {
  const ConsensusResult* consensus = nullptr;  ///< profiles G x P (sprung) or G x 2P (half-car), grid_m
  std::vector<std::size_t> pass_vehicle;       ///< per pass: index of its vehicle (0 .. V-1)
  std::vector<double> pass_datum_offset_m;     ///< per pass: alignment offset relative to the datum (0 if none)
  double report_start_m = 0.0, report_end_m = 0.0;  ///< the reported stretch
  double iri_m_per_km = 0.0;                   ///< the reported IRI
  double grid_spacing_m = 0.05;
  double drift_cutoff_wavelength_m = 100.0;
  IriOptions iri{};
};

/// Throws std::invalid_argument on inconsistent input (sizes, no passes).
IriInterval iri_interval(const Section& section, const IriIntervalInput& input, const IriIntervalOptions& options);

/// The combination of part 1 and 2 above for a given bootstrap interval (studies re-tune
/// m_low / m_high with it without re-solving).
IriInterval combine_iri_interval(double iri_m_per_km, double bootstrap_low_m_per_km, double bootstrap_high_m_per_km,
                                 double model_error_low, double model_error_high);

}  // namespace roadfleet
