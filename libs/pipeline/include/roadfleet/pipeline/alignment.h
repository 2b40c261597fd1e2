#pragma once
// Registration of profiles in the distance domain.
//
// Passes of the same road disagree in chainage by metres (GPS error of the map
// matching's offset, speed errors). The profile a pass computes is dominated by the road,
// not by the exact vehicle parameters, so a profile inverted with nominal parameters
// is enough to find the shift. Both profiles are detrended and band-passed to
// [min_wavelength, max_wavelength] (band_pass_wavelength); the normalised
// cross-correlation
//     c(k) = sum_j a(x_j) b(x_j + k h) / sqrt(sum a^2 sum b^2)   over their overlap
// is evaluated for |k h| <= max_lag and the peak is refined by a parabola through its
// neighbours (sub-sample). offset = k* h: b(x + offset) matches a(x), i.e. subtract
// `offset` from b's chainage to align it with a.
#include <span>

namespace roadfleet {

struct AlignmentResult {
  double offset_m = 0.0;       ///< subtract from the moving profile's chainage
  double correlation = 0.0;    ///< normalised peak correlation
  bool valid = false;          ///< peak inside the window (not on its edge) and overlap long enough
};

/// Both profiles on the same grid (spacing_m, NaN where not covered); only the
/// finite overlap counts.
AlignmentResult align_profiles(std::span<const double> reference_m, std::span<const double> moving_m, double spacing_m,
                               double max_lag_m, double min_wavelength_m = 1.0, double max_wavelength_m = 30.0);

}  // namespace roadfleet
