#pragma once
// Speed and travelled distance of a pass at every sample, from its sparse GPS fixes.
#include <vector>

#include "roadfleet/passfile/pass.h"

namespace roadfleet {

/// Extrapolation of the fix speeds beyond the first and last fix, at most this long
/// (then held): a vehicle accelerating at 1.5 m/s² would be 0.75 m off after 1 s of hold.
inline constexpr double kMaxSpeedExtrapolation_s = 1.0;

/// Speed at every sample from the fixes' speeds (one per instant; later duplicates
/// ignored): modified Akima cubic (Boost.Math makima) through them, which follows the
/// smooth speed of a vehicle between 1 Hz fixes (linear interpolation leaves ~0.2 m of
/// distance error where it accelerates) without overshooting at noisy fixes; continued
/// linearly with the end slope for up to kMaxSpeedExtrapolation_s before the first and
/// after the last fix, then held; never negative. Fewer than four fixes: piecewise
/// linear, held at the ends. Throws std::invalid_argument if the pass has no fix.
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
