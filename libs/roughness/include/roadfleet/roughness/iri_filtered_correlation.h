#pragma once
// IRI-filtered cross-correlation of two profiles: the profile-agreement measure of
// profiler certification (Karamihas 2002, "Development of cross correlation for
// objective comparison of profiles"; AASHTO R 56), where rho >= 0.90 counts as
// "accurate" and >= 0.92 as repeatable.
//
// Both profiles are put on a grid of spacing_m (0.05 m) over the estimate's stretch
// [x0, x1], each is passed through the IRI quarter-car (the Golden Car at 80 km/h after
// the 250 mm moving average, iri.h: iri_filtered_slope), in the direction of travel, and
//     rho(d) = 2 sum_i a_i b_i(d) / (sum_i a_i^2 + sum_i b_i(d)^2)
// with a the filtered estimate at x_i and b(d) the filtered reference sampled at x_i + d.
// rho is 1 only for equal shape AND amplitude (a scale factor s gives 2s / (1 + s^2)).
// The reported rho is the largest over d = k spacing_m, |d| <= max_offset_m; d is the
// longitudinal offset of the estimate's datum:
//     reference(x + d) matches estimate(x),
// so an estimate whose chainage reads 1.2 m short of the truth (estimate(x) =
// truth(x + 1.2)) gives d = +1.2 m (the sign convention of evaluation.h's
// chainage_offset_m).
//
// The reference is filtered over the same shifted stretch for every d (not once over a
// longer stretch), from the same ASTM initial state, so that identical stretches give
// exactly rho = 1: the Golden Car's start transient (~7 m) is common to both.
#include <span>

#include "roadfleet/road/road_profile.h"
#include "roadfleet/roughness/iri.h"

namespace roadfleet {

struct IriFilteredCorrelationOptions {
  double spacing_m = 0.05;     ///< common grid (AASHTO R 56 / ProVAL)
  double max_offset_m = 3.0;   ///< offsets searched, +-
  IriOptions iri{};            ///< Golden Car, 80 km/h, ASTM 250 mm moving average
};

struct IriFilteredCorrelation {
  double rho = 0.0;            ///< at the best offset
  double best_offset_m = 0.0;  ///< d of the header comment
};

/// Estimate (strictly increasing chainage, >= 2 samples spanning >= 2 grid steps) vs a
/// uniform reference profile. `reverse`: travel towards lower chainage (the quarter car
/// runs from the high end). Offsets for which the reference does not cover the shifted
/// stretch are skipped; throws std::invalid_argument on bad input or if no offset fits.
IriFilteredCorrelation iri_filtered_correlation(std::span<const double> chainage_m,
                                                std::span<const double> elevation_m, const RoadProfile& reference,
                                                bool reverse = false, const IriFilteredCorrelationOptions& options = {});

}  // namespace roadfleet
