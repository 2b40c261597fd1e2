#include "roadfleet/pipeline/alignment.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "roadfleet/signal/band_pass.h"
#include "roadfleet/signal/cross_correlation.h"

namespace roadfleet {

namespace {

// Finite run [first, last) of a NaN-padded profile.
void finite_run(std::span<const double> x, std::size_t& first, std::size_t& last) {
  first = 0;
  while (first < x.size() && !std::isfinite(x[first])) ++first;
  last = x.size();
  while (last > first && !std::isfinite(x[last - 1])) --last;
}

}  // namespace

BandPassedProfile band_passed_profile(std::span<const double> profile_m, double spacing_m, double min_wavelength_m,
                                      double max_wavelength_m) {
  BandPassedProfile out;
  out.values.assign(profile_m.size(), NAN);
  finite_run(profile_m, out.first, out.last);
  if (out.last - out.first < 8 || !(spacing_m > 0)) return out;
  // Each finite run band-passed on its own (own detrend), NaN outside.
  const auto f = band_pass_wavelength(profile_m.subspan(out.first, out.last - out.first), spacing_m, min_wavelength_m,
                                      max_wavelength_m);
  std::copy(f.begin(), f.end(), out.values.begin() + static_cast<std::ptrdiff_t>(out.first));
  return out;
}

AlignmentResult align_profiles(std::span<const double> reference_m, std::span<const double> moving_m, double spacing_m,
                               double max_lag_m, double min_wavelength_m, double max_wavelength_m) {
  const std::size_t n = std::min(reference_m.size(), moving_m.size());
  if (n < 8 || !(spacing_m > 0)) return {};
  return align_band_passed(band_passed_profile(reference_m.first(n), spacing_m, min_wavelength_m, max_wavelength_m),
                           band_passed_profile(moving_m.first(n), spacing_m, min_wavelength_m, max_wavelength_m),
                           spacing_m, max_lag_m, max_wavelength_m);
}

AlignmentResult align_band_passed(const BandPassedProfile& reference, const BandPassedProfile& moving,
                                  double spacing_m, double max_lag_m, double max_wavelength_m) {
  AlignmentResult r;
  const std::size_t n = std::min(reference.values.size(), moving.values.size());
  if (n < 8 || !(spacing_m > 0)) return r;
  const std::size_t a0 = reference.first, a1 = std::min(reference.last, n);
  const std::size_t b0 = moving.first, b1 = std::min(moving.last, n);
  if (a1 < a0 + 8 || b1 < b0 + 8) return r;
  const std::vector<double>& a = reference.values;
  const std::vector<double>& b = moving.values;
  const long K = static_cast<long>(std::floor(max_lag_m / spacing_m));
  const long nn = static_cast<long>(n);
  // c(k) = sum_j a[j] b[j + k] / sqrt(sum a^2 sum b^2) over the overlap: the products by
  // FFT over the finite runs (zero outside them, so every lag sums its overlap only), the
  // squares from running sums.
  std::vector<double> az(n, 0.0), bz(n, 0.0);
  std::copy(a.begin() + static_cast<std::ptrdiff_t>(a0), a.begin() + static_cast<std::ptrdiff_t>(a1),
            az.begin() + static_cast<std::ptrdiff_t>(a0));
  std::copy(b.begin() + static_cast<std::ptrdiff_t>(b0), b.begin() + static_cast<std::ptrdiff_t>(b1),
            bz.begin() + static_cast<std::ptrdiff_t>(b0));
  const std::vector<double> ab = lagged_products(az, bz, static_cast<std::size_t>(K));
  std::vector<double> a2(n + 1, 0.0), b2(n + 1, 0.0);  // sums of squares of [0, i)
  for (std::size_t j = 0; j < n; ++j) a2[j + 1] = a2[j] + az[j] * az[j], b2[j + 1] = b2[j] + bz[j] * bz[j];
  std::vector<double> c(2 * K + 1, NAN);
  const double min_overlap = std::max(8.0, 2.0 * max_wavelength_m / spacing_m);
  for (long k = -K; k <= K; ++k) {
    const long j0 = std::max<long>(static_cast<long>(a0), static_cast<long>(b0) - k);
    const long j1 = std::min<long>(static_cast<long>(a1), static_cast<long>(b1) - k);
    if (j1 - j0 < min_overlap || j1 > nn) continue;
    const double aa = a2[static_cast<std::size_t>(j1)] - a2[static_cast<std::size_t>(j0)];
    const double bb = b2[static_cast<std::size_t>(j1 + k)] - b2[static_cast<std::size_t>(j0 + k)];
    if (aa > 0 && bb > 0) c[static_cast<std::size_t>(k + K)] = ab[static_cast<std::size_t>(k + K)] / std::sqrt(aa * bb);
  }
  long best = -1;
  for (long i = 0; i < static_cast<long>(c.size()); ++i)
    if (std::isfinite(c[i]) && (best < 0 || c[i] > c[best])) best = i;
  if (best < 0) return r;
  double frac = 0.0;
  const bool interior = best > 0 && best + 1 < static_cast<long>(c.size()) && std::isfinite(c[best - 1]) &&
                        std::isfinite(c[best + 1]);
  if (interior) {
    // Parabola through the peak and its neighbours.
    const double ym = c[best - 1], y0 = c[best], yp = c[best + 1];
    const double den = ym - 2 * y0 + yp;
    if (den < 0) frac = 0.5 * (ym - yp) / den;
  }
  r.offset_m = (static_cast<double>(best - K) + frac) * spacing_m;
  r.correlation = c[best];
  r.valid = interior;
  return r;
}

std::vector<double> align_profiles_windowed(std::span<const double> reference_m, std::span<const double> moving_m,
                                            double spacing_m, const WindowedAlignmentOptions& o) {
  ReferenceWindows windows;
  return align_profiles_windowed(reference_m, moving_m, spacing_m, o, windows);
}

std::vector<double> align_profiles_windowed(std::span<const double> reference_m, std::span<const double> moving_m,
                                            double spacing_m, const WindowedAlignmentOptions& o,
                                            ReferenceWindows& windows) {
  const std::size_t n = std::min(reference_m.size(), moving_m.size());
  std::vector<double> out(n, 0.0);
  if (!(o.window_m > 0) || !(o.step_m > 0) || n < 8) return out;
  std::size_t a0, a1, b0, b1;
  finite_run(reference_m.first(n), a0, a1);
  finite_run(moving_m.first(n), b0, b1);
  const std::size_t lo = std::max(a0, b0), hi = std::min(a1, b1);
  const auto half = static_cast<std::size_t>(0.5 * o.window_m / spacing_m);
  const auto step = std::max<std::size_t>(1, static_cast<std::size_t>(o.step_m / spacing_m));
  if (hi <= lo + 2 * half) return out;
  std::vector<double> centre, offset;
  for (std::size_t c = lo + half; c + half <= hi; c += step) {
    // align_profiles of the two windows, the reference's band-passed once per first sample.
    const double max_wavelength_m = o.window_m / 3.0;
    auto [ref, fresh] = windows.by_first_sample.try_emplace(c - half);
    if (fresh)
      ref->second = band_passed_profile(reference_m.subspan(c - half, 2 * half), spacing_m, o.min_wavelength_m,
                                        max_wavelength_m);
    const AlignmentResult w = align_band_passed(
        ref->second,
        band_passed_profile(moving_m.subspan(c - half, 2 * half), spacing_m, o.min_wavelength_m, max_wavelength_m),
        spacing_m, o.max_lag_m, max_wavelength_m);
    if (w.valid && w.correlation >= o.min_correlation) {
      centre.push_back(static_cast<double>(c));
      offset.push_back(w.offset_m);
    }
  }
  if (centre.size() < 2) return out;
  std::vector<double> smooth = offset;
  for (std::size_t k = 1; k + 1 < offset.size(); ++k) {
    double t[3] = {offset[k - 1], offset[k], offset[k + 1]};
    std::sort(t, t + 3);
    smooth[k] = t[1];
  }
  for (std::size_t j = 0; j < n; ++j) {
    const double x = static_cast<double>(j);
    if (x <= centre.front()) out[j] = smooth.front();
    else if (x >= centre.back()) out[j] = smooth.back();
    else {
      const std::size_t k = static_cast<std::size_t>(std::upper_bound(centre.begin(), centre.end(), x) - centre.begin());
      const double w = (x - centre[k - 1]) / (centre[k] - centre[k - 1]);
      out[j] = smooth[k - 1] + w * (smooth[k] - smooth[k - 1]);
    }
  }
  return out;
}

}  // namespace roadfleet
