#pragma once
// How far above its sensor's noise a measured signal stands in a band, read off the
// signal's own spectrum.
//
// The sensor noise of drive-by recordings is white over the whole sampled band, while
// the body's response to the road falls off steeply above the wheel hop (< 30 Hz for
// road vehicles: above it the suspension and tyre filter the road out). So the Welch PSD
// in the top of the band, [kNoiseBandLowFraction, kNoiseBandHighFraction] x the sample
// rate, is the noise floor N (its median, robust to a stray line), and in a band of
// interest the signal's own PSD S(f) = P(f) - N. band_snr is mean(P) / N - 1 over the
// band: the signal-to-noise power per frequency bin there (0: noise only). It is what
// decides whether the short-wavelength end of a band can be trusted for calibration
// (consensus/fleet_consensus.h), independent of what the recorder calls its SNR
// (Eq. 34-35 spreads the noise over the whole sampled band).
#include <span>

namespace roadfleet {

inline constexpr double kNoiseBandLowFraction = 0.30;   ///< of the sample rate
inline constexpr double kNoiseBandHighFraction = 0.45;

struct BandSnr {
  double noise_density = 0.0;   ///< N, signal unit^2 / Hz
  double band_density = 0.0;    ///< mean PSD over [f_lo, f_hi]
  double snr = 0.0;             ///< band_density / noise_density - 1 (infinite if N = 0)
};

/// Throws std::invalid_argument unless dt_s > 0, 0 < f_lo < f_hi < kNoiseBandLowFraction / dt_s
/// and the signal has at least 256 samples.
BandSnr band_snr(std::span<const double> signal, double dt_s, double f_lo_hz, double f_hi_hz);

}  // namespace roadfleet
