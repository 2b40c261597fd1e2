#pragma once
// One-sided power spectral density by Welch's method (averaged modified periodograms).
// Used to check generated ISO 8608 road profiles and to estimate the road class of a
// computed profile. For a profile in m sampled every spacing_m metres the frequency axis
// is in cycles/m and the density in m^2/(cycles/m) = m^3, the unit of ISO 8608 Gd(n).
#include <cstddef>
#include <span>
#include <vector>

namespace roadfleet {

/// What is removed from each segment before windowing.
enum class WelchDetrend { None, Mean, Linear };

struct Psd {
  std::vector<double> frequency;  ///< k / (segment_length * spacing), k = 0 .. segment_length/2
  std::vector<double> density;    ///< one-sided PSD at each frequency (signal unit^2 per frequency unit)
  std::size_t segment_length = 0; ///< samples per segment actually used
  std::size_t segment_count = 0;  ///< number of averaged segments
  double frequency_resolution() const { return frequency.size() > 1 ? frequency[1] : 0.0; }
};

/// Welch PSD of a uniformly sampled signal x (sample interval `spacing`, in s or m):
/// segments of `segment_length` samples with 50 % overlap (hop segment_length/2; the
/// last samples that do not fill a segment are dropped), each detrended and multiplied by
/// a periodic Hann window w, then
///     P(f_k) = c_k / (fs sum(w^2) K) * sum_segments |FFT(w x)_k|^2,   fs = 1/spacing,
/// c_k = 2 for 0 < k < N/2 and 1 at DC and at Nyquist (N even), K segments. With this
/// scaling sum_k P(f_k) df is exactly the window-weighted mean square
/// sum(w^2 x^2)/sum(w^2) of the detrended segments, averaged (Parseval), so for a
/// stationary signal its expectation is the variance. segment_length is clamped to x.size();
/// throws std::invalid_argument if spacing <= 0 or fewer than 4 samples remain.
Psd welch_psd(std::span<const double> x, double spacing, std::size_t segment_length,
              WelchDetrend detrend = WelchDetrend::Mean);

/// Integral of the PSD over [f_lo, f_hi] by the rectangle rule (bin k covers
/// f_k +- df/2, bins whose centre lies in the interval are summed): the signal power in
/// that band.
double band_power(const Psd& psd, double f_lo, double f_hi);

}  // namespace roadfleet
