#pragma once
// From the time axis of a pass to the distance axis of the road.
#include <span>
#include <vector>

namespace roadfleet {

/// Per-sample values of one axle at that axle's chainage, linearly resampled at grid_m.
/// Chainage may run either way (a vehicle driving towards lower chainage) but must be
/// monotonic; grid points outside the covered range are NaN.
std::vector<double> resample_on_chainage(std::span<const double> chainage_m, std::span<const double> values,
                                         std::span<const double> grid_m);

/// Chainage of the rear axle: the front's, one wheelbase behind in the direction of travel.
std::vector<double> rear_axle_chainage(std::span<const double> front_chainage_m, double wheelbase_m, int direction);

}  // namespace roadfleet
