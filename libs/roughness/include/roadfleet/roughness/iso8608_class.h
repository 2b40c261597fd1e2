#pragma once
// ISO 8608 class of a profile from its spectrum: the Welch PSD (roadfleet/signal/psd.h,
// Hann, 50 % overlap, linear detrend per segment) is fitted with
//     ln P(n_k) = ln Gd(n0) - w ln(n_k / n0),   w fixed (2),
// by least squares in log space over the bins n_k inside the band; each bin is weighted
// by its share of log-frequency (dn / n_k) so every octave of the band counts the same,
// rather than the many high-frequency bins dominating. The closed form is the weighted
// mean of ln P(n_k) + w ln(n_k / n0). The class is the one whose limits hold the fitted
// Gd(n0) (iso8608_class_from_gd). The averaging of log periodograms biases ln Gd low by
// about 1/(number of averaged segments), a few per cent: far inside the factor-2 class
// limits.
#include <cstddef>
#include <span>

#include "roadfleet/road/iso8608.h"
#include "roadfleet/road/road_profile.h"

namespace roadfleet {

struct Iso8608FitOptions {
  double min_frequency_cycles_per_m = 0.05;
  double max_frequency_cycles_per_m = 2.0;
  /// Welch segment length; <= 0 picks a quarter of the profile (7 half-overlapping
  /// segments). The band used starts at max(min_frequency, 2 / segment length) and
  /// ends at min(max_frequency, half the Nyquist frequency 1/(4 spacing)).
  double segment_length_m = 0.0;
  double waviness = kIso8608Waviness;
};

struct Iso8608Estimate {
  double gd_n0_m3 = 0.0;                 ///< fitted Gd(n0)
  Iso8608Class iso_class = Iso8608Class::A;
  double min_frequency_cycles_per_m = 0.0;  ///< band actually used
  double max_frequency_cycles_per_m = 0.0;
  std::size_t bins = 0;                  ///< PSD bins in the fit
  double rms_log_residual = 0.0;         ///< weighted RMS of ln(P / fit)
};

/// Throws std::invalid_argument if spacing <= 0, the profile has fewer than 16 samples,
/// or no PSD bin falls in the band (profile too short or too coarse for it).
Iso8608Estimate estimate_iso8608_class(std::span<const double> elevation_m, double spacing_m,
                                       const Iso8608FitOptions& options = {});
Iso8608Estimate estimate_iso8608_class(const RoadProfile& profile, const Iso8608FitOptions& options = {});

}  // namespace roadfleet
