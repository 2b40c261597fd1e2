#pragma once
// A profile net of the power of a noise it carries, given an independent draw of that noise.
//
// A fleet profile is the road plus the mean of its passes' sensor noise through the inverse
// (consensus/noise_twin.h). The noise is independent of the road, so in expectation its
// power adds to the road's in every wavenumber, P_x = P_road + P_noise, and the IRI (the
// mean rectified slope of a linear filter's output, proportional to its rms for a Gaussian
// process) comes out high by sqrt(1 + P_noise / P_road) in its band. Spectral power
// subtraction (Boll 1979, IEEE Trans. ASSP 27(2)) scales each wavenumber k by
//   g_k = sqrt(1 - min(N_k / X_k, max_noise_fraction)),
// with X_k and N_k the profile's and the draw's power summed over the octave k / sqrt 2 ..
// k sqrt 2 (one draw's power per bin scatters by 100 %; over an octave of the bins of a
// 100 m section at 1 m wavelength, about 10 %), so that the result's power in each octave
// is the profile's minus the noise's. The phase is kept. The transform is the cosine
// transform (the even extension, as band_pass.h): no seam at the ends.
// max_noise_fraction bounds what one draw can take: where it says the band is noise, the
// band keeps at least sqrt(1 - max_noise_fraction) of its amplitude.
#include <span>
#include <vector>

namespace roadfleet {

struct NoisePowerOptions {
  double max_noise_fraction = 0.9;  ///< of the profile's power in an octave, in [0, 1)
};

/// `profile_m` less the power of `noise_draw_m` (same grid and length, an independent
/// realisation of the noise `profile_m` carries), as above. Sizes below 4 or a draw of
/// zeros return the profile unchanged. Throws std::invalid_argument on different sizes or
/// max_noise_fraction outside [0, 1).
std::vector<double> subtract_noise_power(std::span<const double> profile_m, std::span<const double> noise_draw_m,
                                         const NoisePowerOptions& options = {});

struct PassPowerOptions {
  double max_gain = 2.0;  ///< bound on an octave's amplitude gain
  /// w in [0, 1]: each octave's gain g is applied as g^w, so that its power is
  /// P_profile^(1 - w) P_passes^w, the geometric mean of the two estimates of the road's
  /// power; 0 leaves the profile as it is, 1 gives it the passes' power.
  double weight = 1.0;
};

/// `profile_m` scaled, octave by octave (bins as above, phase kept), so that its power is
/// the median over the passes of each one's power net of its noise draw's (`passes_m[p]`
/// less `pass_noise_draws_m[p]`, one draw of that pass's own noise, same grid): the road's
/// power as one pass carries it, which a mean over passes loses where their profiles
/// disagree in phase (registration errors) and gains where their noise adds. The median, not
/// the mean: a pass inverted with parameters a few per cent off carries the road at a gain
/// 1 + e, and the mean of (1 + e)^2 over passes exceeds 1 by the spread of e, its median
/// does not. Gains are bounded to [sqrt(1 - max_noise_fraction), max_gain], then raised to
/// pass_options.weight. Throws std::invalid_argument on different sizes or a weight outside
/// [0, 1].
std::vector<double> match_pass_power(std::span<const double> profile_m, std::span<const std::vector<double>> passes_m,
                                     std::span<const std::vector<double>> pass_noise_draws_m,
                                     const NoisePowerOptions& options = {}, const PassPowerOptions& pass_options = {});

}  // namespace roadfleet
