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
#include <cstddef>
#include <map>
#include <span>
#include <vector>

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

/// The band-passed finite run of a profile, as align_profiles correlates it: NaN outside
/// [first, last). Made once, it can be correlated with many others (a section's passes
/// against one reference, each pass in every round) with the same result as
/// align_profiles on the raw profiles.
struct BandPassedProfile {
  std::vector<double> values;
  std::size_t first = 0, last = 0;
};

BandPassedProfile band_passed_profile(std::span<const double> profile_m, double spacing_m, double min_wavelength_m,
                                      double max_wavelength_m);

/// align_profiles of the two raw profiles (same size) from their band-passed runs;
/// max_wavelength_m sets the minimum overlap, as there.
AlignmentResult align_band_passed(const BandPassedProfile& reference, const BandPassedProfile& moving,
                                  double spacing_m, double max_lag_m, double max_wavelength_m);

/// Residual alignment along a profile: chainage errors are not a constant offset (GPS
/// speed noise integrates to a random walk of ~0.3 m over a 140 m segment, enough to
/// blur the 1-3 m wavelengths IRI weighs most when passes are averaged). align_profiles
/// over windows of window_m every step_m, with lags up to max_lag_m and the band
/// [min_wavelength, window_m / 3]; each window's offset is kept when its peak is valid
/// and its correlation >= min_correlation, the kept offsets are smoothed by a running
/// median of three and interpolated linearly (held constant beyond the first and last
/// window). Returns the offset (m, subtract from the moving chainage) at every grid
/// point; zero everywhere when fewer than two windows are kept.
struct WindowedAlignmentOptions {
  double window_m = 25.0;    ///< 0 disables the windowed refinement
  double step_m = 8.0;
  double max_lag_m = 1.5;
  double min_wavelength_m = 0.7;
  double min_correlation = 0.6;
};

std::vector<double> align_profiles_windowed(std::span<const double> reference_m, std::span<const double> moving_m,
                                            double spacing_m, const WindowedAlignmentOptions& options);

/// The band-passed windows of one reference, kept between align_profiles_windowed calls
/// against it with the same spacing and options (a section's passes, whose windows
/// mostly fall on the same samples): by first sample. Start with an empty one.
struct ReferenceWindows {
  std::map<std::size_t, BandPassedProfile> by_first_sample;
};

/// The same result as above; reference windows band-passed before are taken from `windows`.
std::vector<double> align_profiles_windowed(std::span<const double> reference_m, std::span<const double> moving_m,
                                            double spacing_m, const WindowedAlignmentOptions& options,
                                            ReferenceWindows& windows);

}  // namespace roadfleet
