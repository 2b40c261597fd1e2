#include "roadfleet/pipeline/alignment.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "roadfleet/signal/band_pass.h"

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

AlignmentResult align_profiles(std::span<const double> reference_m, std::span<const double> moving_m, double spacing_m,
                               double max_lag_m, double min_wavelength_m, double max_wavelength_m) {
  AlignmentResult r;
  const std::size_t n = std::min(reference_m.size(), moving_m.size());
  if (n < 8 || !(spacing_m > 0)) return r;
  std::size_t a0, a1, b0, b1;
  finite_run(reference_m.first(n), a0, a1);
  finite_run(moving_m.first(n), b0, b1);
  if (a1 - a0 < 8 || b1 - b0 < 8) return r;
  // Band-pass each finite run separately (own detrend), NaN outside.
  std::vector<double> a(n, NAN), b(n, NAN);
  {
    const auto fa = band_pass_wavelength(reference_m.subspan(a0, a1 - a0), spacing_m, min_wavelength_m, max_wavelength_m);
    const auto fb = band_pass_wavelength(moving_m.subspan(b0, b1 - b0), spacing_m, min_wavelength_m, max_wavelength_m);
    for (std::size_t i = 0; i < fa.size(); ++i) a[a0 + i] = fa[i];
    for (std::size_t i = 0; i < fb.size(); ++i) b[b0 + i] = fb[i];
  }
  const long K = static_cast<long>(std::floor(max_lag_m / spacing_m));
  const long nn = static_cast<long>(n);
  // c(k) = sum_j a[j] b[j + k] / sqrt(sum a^2 sum b^2) over the overlap.
  std::vector<double> c(2 * K + 1, NAN);
  const double min_overlap = std::max(8.0, 2.0 * max_wavelength_m / spacing_m);
  for (long k = -K; k <= K; ++k) {
    const long j0 = std::max<long>(static_cast<long>(a0), static_cast<long>(b0) - k);
    const long j1 = std::min<long>(static_cast<long>(a1), static_cast<long>(b1) - k);
    if (j1 - j0 < min_overlap || j1 > nn) continue;
    double sab = 0, saa = 0, sbb = 0;
    for (long j = j0; j < j1; ++j) {
      const double x = a[j], y = b[j + k];
      sab += x * y;
      saa += x * x;
      sbb += y * y;
    }
    if (saa > 0 && sbb > 0) c[k + K] = sab / std::sqrt(saa * sbb);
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
    const AlignmentResult w = align_profiles(reference_m.subspan(c - half, 2 * half), moving_m.subspan(c - half, 2 * half),
                                             spacing_m, o.max_lag_m, o.min_wavelength_m, o.window_m / 3.0);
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
