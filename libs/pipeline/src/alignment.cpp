#include "roadfleet/pipeline/alignment.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <tuple>
#include <utility>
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

// The correlation sums of one lag, each accumulated in increasing j as a plain loop
// would: the same values bit for bit, however many lags are computed together.
struct LagSums {
  double ab = 0, aa = 0, bb = 0;
  // Over j in [j0, j1) of a[j] and b[j + lag].
  void add(const double* a, const double* b, long lag, long j0, long j1) {
    for (long j = j0; j < j1; ++j) {
      const double x = a[j], y = b[j + lag];
      ab += x * y;
      aa += x * x;
      bb += y * y;
    }
  }
};

using Pair = double __attribute__((vector_size(2 * sizeof(double))));

Pair load_pair(const double* p) {
  Pair v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// Lags computed together: their sums are independent chains the processor overlaps
// (one lag's loop waits on its own additions: ~70 % of the fast path's alignment).
constexpr long kLagsAtOnce = 4;  // two pairs below

// Sums of lags k .. k + kLagsAtOnce - 1, overlap(lag) = [j0, j1). The overlaps shrink at
// both ends as the lag grows, so each lag's own head comes first, then the stretch all
// share, in one loop, then each lag's own tail: every lag still sums in increasing j.
template <class Overlap>
void correlate_lags(const double* a, const double* b, long k, const Overlap& overlap, LagSums* sums) {
  long lo[kLagsAtOnce], hi[kLagsAtOnce];
  for (long l = 0; l < kLagsAtOnce; ++l) std::tie(lo[l], hi[l]) = overlap(k + l);
  const long shared_lo = lo[0], shared_hi = std::max(shared_lo, hi[kLagsAtOnce - 1]);
  for (long l = 0; l < kLagsAtOnce; ++l) sums[l].add(a, b, k + l, lo[l], std::min(shared_lo, hi[l]));
  // Lags (0, 1) and (2, 3) as pairs in SSE2 registers: each lane adds as the scalar loop
  // does (no fused multiply-add on the base x86-64 target), in registers.
  Pair ab01 = {sums[0].ab, sums[1].ab}, ab23 = {sums[2].ab, sums[3].ab};
  Pair aa01 = {sums[0].aa, sums[1].aa}, aa23 = {sums[2].aa, sums[3].aa};
  Pair bb01 = {sums[0].bb, sums[1].bb}, bb23 = {sums[2].bb, sums[3].bb};
  for (long j = shared_lo; j < shared_hi; ++j) {
    const Pair x = {a[j], a[j]}, xx = x * x;
    const Pair y01 = load_pair(b + j + k), y23 = load_pair(b + j + k + 2);
    ab01 += x * y01;
    ab23 += x * y23;
    aa01 += xx;
    aa23 += xx;
    bb01 += y01 * y01;
    bb23 += y23 * y23;
  }
  const Pair ab[2] = {ab01, ab23}, aa[2] = {aa01, aa23}, bb[2] = {bb01, bb23};
  for (long l = 0; l < kLagsAtOnce; ++l) {
    sums[l].ab = ab[l / 2][l % 2], sums[l].aa = aa[l / 2][l % 2], sums[l].bb = bb[l / 2][l % 2];
    sums[l].add(a, b, k + l, std::max(shared_hi, lo[l]), hi[l]);
  }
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
  // c(k) = sum_j a[j] b[j + k] / sqrt(sum a^2 sum b^2) over the overlap.
  std::vector<double> c(2 * K + 1, NAN);
  const double min_overlap = std::max(8.0, 2.0 * max_wavelength_m / spacing_m);
  const auto overlap = [&](long k) {
    return std::pair{std::max<long>(static_cast<long>(a0), static_cast<long>(b0) - k),
                     std::min<long>(static_cast<long>(a1), static_cast<long>(b1) - k)};
  };
  for (long k = -K; k <= K; k += kLagsAtOnce) {
    const long lags = std::min<long>(kLagsAtOnce, K + 1 - k);
    LagSums sums[kLagsAtOnce];
    if (lags == kLagsAtOnce) {
      correlate_lags(a.data(), b.data(), k, overlap, sums);
    } else {
      for (long l = 0; l < lags; ++l) {
        const auto [j0, j1] = overlap(k + l);
        sums[l].add(a.data(), b.data(), k + l, j0, j1);
      }
    }
    for (long l = 0; l < lags; ++l) {
      const auto [j0, j1] = overlap(k + l);
      if (j1 - j0 < min_overlap || j1 > nn) continue;
      const LagSums& s = sums[l];
      if (s.aa > 0 && s.bb > 0) c[k + l + K] = s.ab / std::sqrt(s.aa * s.bb);
    }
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
