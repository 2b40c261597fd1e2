#include "roadfleet/signal/band_pass.h"

#include <unsupported/Eigen/FFT>
#include <cmath>
#include <complex>
#include <stdexcept>

#include "roadfleet/signal/detrend.h"
#include "roadfleet/signal/statistics.h"

namespace roadfleet {

std::vector<double> band_pass_wavelength(std::span<const double> profile_m, double spacing_m,
                                         double min_wavelength_m, double max_wavelength_m) {
  if (!(spacing_m > 0) || !(min_wavelength_m > 0) || !(max_wavelength_m > min_wavelength_m))
    throw std::invalid_argument("band_pass_wavelength: need spacing > 0 and 0 < min < max wavelength");
  const std::size_t n = profile_m.size();
  if (n < 4) return std::vector<double>(n, 0.0);
  const std::vector<double> d = detrend_polynomial(profile_m, 1);
  // Even extension (x, reversed x): periodic without a jump at the seam, so leakage of
  // the strong long wavelengths into the band falls off as 1/k^2.
  const std::size_t m = 2 * n;
  std::vector<double> ext(m);
  for (std::size_t i = 0; i < n; ++i) ext[i] = ext[m - 1 - i] = d[i];
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spec;
  fft.fwd(spec, ext);
  const double length_m = static_cast<double>(m) * spacing_m;
  for (std::size_t k = 0; k < spec.size(); ++k) {
    const std::size_t kk = k <= m / 2 ? k : m - k;
    const double wavelength = kk == 0 ? INFINITY : length_m / static_cast<double>(kk);
    if (wavelength < min_wavelength_m || wavelength > max_wavelength_m) spec[k] = 0.0;
  }
  std::vector<double> back;
  fft.inv(back, spec);
  back.resize(n);
  return back;
}

double band_error(std::span<const double> estimate_m, std::span<const double> truth_m, double spacing_m,
                  double min_wavelength_m, double max_wavelength_m) {
  if (estimate_m.size() != truth_m.size()) throw std::invalid_argument("band_error: signals differ in length");
  const auto e = band_pass_wavelength(estimate_m, spacing_m, min_wavelength_m, max_wavelength_m);
  const auto t = band_pass_wavelength(truth_m, spacing_m, min_wavelength_m, max_wavelength_m);
  std::vector<double> diff(e.size());
  for (std::size_t i = 0; i < e.size(); ++i) diff[i] = e[i] - t[i];
  const double rt = rms(t);
  return rt > 0 ? rms(diff) / rt : INFINITY;
}

double band_correlation(std::span<const double> estimate_m, std::span<const double> truth_m,
                        double spacing_m, double min_wavelength_m, double max_wavelength_m) {
  if (estimate_m.size() != truth_m.size()) throw std::invalid_argument("band_correlation: signals differ in length");
  return correlation(band_pass_wavelength(estimate_m, spacing_m, min_wavelength_m, max_wavelength_m),
                     band_pass_wavelength(truth_m, spacing_m, min_wavelength_m, max_wavelength_m));
}

}  // namespace roadfleet
