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
#include <array>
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

/// The noise floor N alone (one-sided, signal unit^2 / Hz): the median Welch PSD over the
/// noise band. White noise of this density has the variance N / (2 dt_s). Throws
/// std::invalid_argument unless dt_s > 0 and the signal has at least 256 samples.
double noise_floor_density(std::span<const double> signal, double dt_s);

// The band limit of one pass from its own noise floor (fleetctl invert's default).
//
// The inverse is linear and time-invariant, so it maps the measured signal and its noise
// through the same transfer function: the profile's signal-to-noise ratio at a wavelength
// is the measured signal's at the matching frequency v / wavelength. A band is worth
// keeping while its content stands above the noise; past that the band limit should cut.
// So the shortest kept wavelength is the shortest candidate whose band [w, 1.2 w] has a
// band_snr of at least kCleanBandMinSnr in every measured signal (body acceleration and,
// for a half-car, pitch rate). Noise-free data keep the shortest candidate, 0.3 m (below
// it the tyre patch averages the road away); a noisy sensor falls back towards 2 m.
// Measured on the exact model (libs/inverse/tests, Table 1 half-car at 20 m/s): see there.

/// Candidate shortest wavelengths, shortest first.
inline constexpr std::array<double, 6> kShortestWavelengthCandidates_m{0.3, 0.5, 0.7, 1.0, 1.5, 2.0};
/// Band SNR a candidate's band must reach in every signal (see above).
inline constexpr double kCleanBandMinSnr = 3.0;

struct CleanBand {
  double shortest_wavelength_m = kShortestWavelengthCandidates_m.back();
  /// Lowest band_snr over the signals at the chosen wavelength (0 if no candidate could
  /// be measured: band above the noise band at this speed, or signals too short).
  double band_snr = 0.0;
  bool measured = false;  ///< false: no candidate qualified; the longest is returned
};

/// The shortest candidate wavelength whose band is clean in every signal, at speed_mps.
/// Candidates whose band lies above kNoiseBandLowFraction of the sample rate cannot be
/// judged and are skipped. Throws std::invalid_argument unless dt_s > 0 and speed_mps > 0.
CleanBand clean_shortest_wavelength(std::span<const std::span<const double>> signals, double dt_s, double speed_mps,
                                    double min_band_snr = kCleanBandMinSnr);

}  // namespace roadfleet
