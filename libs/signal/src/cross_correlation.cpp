#include "roadfleet/signal/cross_correlation.h"

#include <algorithm>
#include <complex>

#include "fft_plans.h"

namespace roadfleet {

std::vector<double> lagged_products(std::span<const double> a, std::span<const double> b, std::size_t max_lag) {
  const std::size_t L = fft::fast_length_at_least(std::max(a.size(), b.size()) + max_lag + 1);
  fft::Plan& forward = fft::plan_for(fft::Transform::real_to_complex, L);
  const std::size_t bins = L / 2 + 1;
  std::fill(std::copy(a.begin(), a.end(), forward.real), forward.real + L, 0.0);
  forward.execute();
  const std::vector<std::complex<double>> fa(forward.spectrum, forward.spectrum + bins);
  std::fill(std::copy(b.begin(), b.end(), forward.real), forward.real + L, 0.0);
  forward.execute();
  fft::Plan& inverse = fft::plan_for(fft::Transform::complex_to_real, L);
  for (std::size_t k = 0; k < bins; ++k) inverse.spectrum[k] = std::conj(fa[k]) * forward.spectrum[k];
  inverse.execute();  // circular sums times L; lag k < 0 at L + k
  const long K = static_cast<long>(max_lag), LL = static_cast<long>(L);
  std::vector<double> c(2 * max_lag + 1);
  for (long k = -K; k <= K; ++k) c[static_cast<std::size_t>(k + K)] = inverse.real[(k + LL) % LL] / static_cast<double>(L);
  return c;
}

}  // namespace roadfleet
