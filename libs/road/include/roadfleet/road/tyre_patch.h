#pragma once
// Tyre-patch (contact footprint) smoothing of a road profile. The paper passes its
// generated profile through a 0.24 m moving-average filter before the vehicles see it;
// ASTM E1926 uses the same operation with a 0.25 m base before computing IRI.
#include <span>
#include <vector>

#include "roadfleet/road/road_profile.h"

namespace roadfleet {

inline constexpr double kTyrePatchLength_m = 0.24;

/// Centred moving average of length window_m of the piecewise-linear profile p through
/// the samples:
///     y(x_i) = 1/(2h) * integral_{x_i - h}^{x_i + h} p(s) ds,
///     h = min(window_m / 2, x_i - x_0, x_last - x_i).
/// End handling: near the ends the window shrinks symmetrically so it stays centred
/// (the first and last samples are returned unchanged); hence constants and linear ramps
/// are reproduced exactly everywhere. When window_m / spacing is an even integer N this
/// is the N+1 point trapezoid-weighted average (weights 1/2, 1, ..., 1, 1/2 over N),
/// whose response is zero at wavelength window_m exactly. window_m <= spacing leaves
/// the profile unchanged. Throws std::invalid_argument on spacing <= 0 or window < 0.
std::vector<double> moving_average(std::span<const double> elevation_m, double spacing_m, double window_m);

/// Same for samples at strictly increasing, not necessarily uniform, chainages (no
/// window <= spacing shortcut here: any window > 0 averages). Throws std::invalid_argument if the sizes differ or chainage is not increasing.
std::vector<double> moving_average(std::span<const double> chainage_m, std::span<const double> elevation_m,
                                   double window_m);

/// The paper's tyre-patch filter: moving_average over patch_length_m (0.24 m).
RoadProfile tyre_patch_filter(const RoadProfile& profile, double patch_length_m = kTyrePatchLength_m);

}  // namespace roadfleet
