#pragma once
// Spectral band-pass in the distance domain, used by the accuracy measures (docs/accuracy.md)
// (band error, band correlation) so every figure is computed the same way.
#include <span>
#include <vector>

namespace roadfleet {

/// Linear detrend, then keep only wavenumbers with wavelength in
/// [min_wavelength_m, max_wavelength_m] (ideal FFT mask over the even extension of the
/// detrended signal, which avoids a wrap-around step).
std::vector<double> band_pass_wavelength(std::span<const double> profile_m, double spacing_m,
                                         double min_wavelength_m, double max_wavelength_m);

/// Band error (docs/accuracy.md): both signals band-passed to [min, max] wavelength, then
/// RMS(estimate - truth) / RMS(truth). Signals must be on the same grid.
double band_error(std::span<const double> estimate_m, std::span<const double> truth_m, double spacing_m,
                  double min_wavelength_m = 0.5, double max_wavelength_m = 30.0);

/// Pearson correlation of the two band-passed signals.
double band_correlation(std::span<const double> estimate_m, std::span<const double> truth_m,
                        double spacing_m, double min_wavelength_m = 0.5, double max_wavelength_m = 30.0);

}  // namespace roadfleet
