#include "roadfleet/signal/band_pass.h"

#include <unsupported/Eigen/FFT>
#include <cmath>
#include <complex>
#include <map>
#include <set>
#include <stdexcept>

#include "roadfleet/signal/detrend.h"
#include "roadfleet/signal/statistics.h"

namespace roadfleet {
namespace {

using cd = std::complex<double>;

bool smooth_size(std::size_t n) {  // only factors 2, 3, 5: Eigen's kissfft has butterflies for them
  for (std::size_t f : {2u, 3u, 5u})
    while (n % f == 0) n /= f;
  return n == 1;
}

// What one thread keeps between transforms (the results are bit for bit those of fresh
// objects: the same twiddles, the same chirp, computed the same way, only not again):
// Eigen's FFT object caches its plans (twiddles) per size; Bluestein keeps the chirp w and
// the transform of its conjugate per (n, direction); the work vectors keep their capacity
// (a fresh 1 MB vector is a fresh mmap, zeroed page by page: 20 % of the time in perf).
// Bounded (a few MB per thread): past kMaxSizes FFT sizes the plans and chirps are dropped
// and rebuilt, past kMaxChirps chirps the chirps.
struct Chirp {
  std::size_t len = 0;
  std::vector<cd> w;   // e^(sign i pi t^2 / n)
  std::vector<cd> fb;  // DFT of the conjugate chirp, wrapped to len
};
struct DftCache {
  static constexpr std::size_t kMaxSizes = 8, kMaxChirps = 4;
  Eigen::FFT<double> fft;
  std::map<std::pair<std::size_t, bool>, Chirp> chirps;
  std::set<std::size_t> fft_sizes;
  std::vector<cd> a, fa, conv;
  void note_size(std::size_t n) {
    if (fft_sizes.insert(n).second && fft_sizes.size() > kMaxSizes) {
      fft.impl().clear();
      chirps.clear();
      fft_sizes = {n};
    }
  }
};

DftCache& dft_cache() {
  thread_local DftCache cache;
  return cache;
}

const Chirp& chirp(DftCache& c, std::size_t n, bool inverse) {
  auto [it, fresh] = c.chirps.try_emplace({n, inverse});
  Chirp& ch = it->second;
  if (!fresh) return ch;
  std::size_t len = 1;
  while (len < 2 * n - 1) len <<= 1;
  ch.len = len;  // the caller noted len (DftCache::note_size) before: nothing clears ch below
  const double sign = inverse ? 1.0 : -1.0;
  ch.w.resize(n);  // t^2 reduced mod 2n in integers for precision
  for (std::size_t t = 0; t < n; ++t) {
    const auto t2 = static_cast<unsigned long long>(t) * t % (2ull * n);
    const double a = sign * M_PI * static_cast<double>(t2) / static_cast<double>(n);
    ch.w[t] = cd(std::cos(a), std::sin(a));
  }
  std::vector<cd> b(len, 0.0);
  b[0] = std::conj(ch.w[0]);
  for (std::size_t t = 1; t < n; ++t) b[t] = b[len - t] = std::conj(ch.w[t]);
  c.fft.fwd(ch.fb, b);
  return ch;
}

// DFT of any size. Eigen's kissfft falls back to an O(n p) DFT for a prime factor p, so a
// profile of 3001 samples (even extension 6002 = 2 x 3001) cost ~100x a power of two:
// the fleet-solver's fast path spent 97 % of its time there (perf, tools/bench). Sizes
// with a large prime factor go through Bluestein's chirp-z identity instead, exact up to
// round-off, on power-of-two FFTs: X_k = w*_k sum_j (x_j w*_j) w_(k-j), w_t = e^(i pi t^2 / n).
std::vector<cd> dft(const std::vector<cd>& x, bool inverse) {
  const std::size_t n = x.size();
  DftCache& c = dft_cache();
  std::vector<cd> out;
  if (n < 64 || smooth_size(n)) {
    c.note_size(n);
    if (inverse) {
      c.fft.inv(out, x);
    } else {
      c.fft.fwd(out, x);
    }
    return out;
  }
  std::size_t len = 1;
  while (len < 2 * n - 1) len <<= 1;
  c.note_size(len);  // may drop the cache: before taking a reference into it
  if (c.chirps.size() >= DftCache::kMaxChirps && !c.chirps.count({n, inverse})) c.chirps.clear();
  const Chirp& ch = chirp(c, n, inverse);
  c.a.assign(len, 0.0);
  for (std::size_t j = 0; j < n; ++j) c.a[j] = x[j] * ch.w[j];
  c.fft.fwd(c.fa, c.a);
  for (std::size_t k = 0; k < len; ++k) c.fa[k] *= ch.fb[k];
  c.fft.inv(c.conv, c.fa);  // Eigen scales the inverse by 1/len
  out.resize(n);
  for (std::size_t k = 0; k < n; ++k) out[k] = c.conv[k] * ch.w[k] / (inverse ? static_cast<double>(n) : 1.0);
  return out;
}

}  // namespace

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
  std::vector<cd> spec = dft(std::vector<cd>(ext.begin(), ext.end()), false);
  const double length_m = static_cast<double>(m) * spacing_m;
  for (std::size_t k = 0; k < spec.size(); ++k) {
    const std::size_t kk = k <= m / 2 ? k : m - k;
    const double wavelength = kk == 0 ? INFINITY : length_m / static_cast<double>(kk);
    if (wavelength < min_wavelength_m || wavelength > max_wavelength_m) spec[k] = 0.0;
  }
  const std::vector<cd> back = dft(spec, true);
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = back[i].real();
  return out;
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
