#include "roadfleet/signal/cross_correlation.h"

#include <algorithm>
#include <complex>
#include <initializer_list>

#include "fftw_plan_cache.h"

namespace roadfleet {
namespace {

// The smallest 2^a 3^b 5^c >= n: the transform's length is free, and these plan and run fast.
std::size_t smooth_size_at_least(std::size_t n) {
  for (std::size_t m = std::max<std::size_t>(n, 1);; ++m) {
    std::size_t r = m;
    for (std::size_t f : {2u, 3u, 5u})
      while (r % f == 0) r /= f;
    if (r == 1) return m;
  }
}

}  // namespace

std::vector<double> lagged_products(std::span<const double> a, std::span<const double> b, std::size_t max_lag) {
  const std::size_t L = smooth_size_at_least(std::max(a.size(), b.size()) + max_lag + 1);
  const fftw::Plan& forward = fftw::plan_for(fftw::Transform::real_to_complex, L);
  const std::size_t bins = L / 2 + 1;
  std::fill(std::copy(a.begin(), a.end(), forward.real), forward.real + L, 0.0);
  forward.execute();
  const std::vector<std::complex<double>> fa(forward.spectrum, forward.spectrum + bins);
  std::fill(std::copy(b.begin(), b.end(), forward.real), forward.real + L, 0.0);
  forward.execute();
  const fftw::Plan& inverse = fftw::plan_for(fftw::Transform::complex_to_real, L);
  for (std::size_t k = 0; k < bins; ++k) inverse.spectrum[k] = std::conj(fa[k]) * forward.spectrum[k];
  inverse.execute();  // circular sums times L; lag k < 0 at L + k
  const long K = static_cast<long>(max_lag), LL = static_cast<long>(L);
  std::vector<double> c(2 * max_lag + 1);
  for (long k = -K; k <= K; ++k) c[static_cast<std::size_t>(k + K)] = inverse.real[(k + LL) % LL] / static_cast<double>(L);
  return c;
}

}  // namespace roadfleet
