#pragma once
// Speed and travelled distance of a pass at every sample, from its sparse GPS fixes.
#include <vector>

#include "roadfleet/passfile/pass.h"

namespace roadfleet {

/// Speed at every sample: linear interpolation in t_s between consecutive fixes' speed,
/// held constant before the first and after the last fix. Throws std::invalid_argument
/// if the pass has no fix.
std::vector<double> speed_at_samples(const Pass& pass);

/// Distance travelled since the first sample, d[0] = 0,
/// d[i] = d[i-1] + (v[i-1] + v[i]) / 2 · (t[i] - t[i-1])  (trapezoidal rule),
/// with v = speed_at_samples(pass). Non-decreasing because speeds are >= 0.
std::vector<double> distance_from_speed(const Pass& pass);

/// Nominal sample interval (t_last - t_first) / (n - 1): unlike
/// Pass::sample_interval_s() it is not affected by the 1 µs rounding of one interval.
/// 0 for fewer than 2 samples.
double nominal_sample_interval_s(const Pass& pass);

}  // namespace roadfleet
