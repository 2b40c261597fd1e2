#include "dct.h"

#include <cmath>
#include <complex>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

#include "fftw_plan_cache.h"

namespace roadfleet::dct {
namespace {

using cd = std::complex<double>;

// What a DFT of n points needs besides the data, per direction (sign -1 forward, +1
// backward): the chirp w_t = e^(sign i pi t^2 / n), the transform of its conjugate over the
// power-of-two length L >= 2n - 1, and the quarter-sample twiddles e^(sign i pi k / 2n).
struct Chirp {
  std::size_t len = 0;
  std::vector<cd> w, conj_w_spectrum, twiddle;
};

const Chirp& chirp(std::size_t n, int sign) {
  // A thread meets a few lengths at a time (a section's grid, its windows, a pass).
  constexpr std::size_t kMaxChirps = 8;
  thread_local std::map<std::pair<std::size_t, int>, Chirp> chirps;
  const auto key = std::pair{n, sign};
  if (auto it = chirps.find(key); it != chirps.end()) return it->second;
  if (chirps.size() >= kMaxChirps) chirps.clear();
  Chirp& c = chirps[key];
  c.len = 1;
  while (c.len < 2 * n - 1) c.len <<= 1;
  c.w.resize(n);
  c.twiddle.resize(n);
  for (std::size_t t = 0; t < n; ++t) {
    const auto t2 = static_cast<unsigned long long>(t) * t % (2ull * n);  // t^2 mod 2n: exact phase
    c.w[t] = std::polar(1.0, sign * M_PI * static_cast<double>(t2) / static_cast<double>(n));
    c.twiddle[t] = std::polar(1.0, sign * M_PI * static_cast<double>(t) / (2.0 * static_cast<double>(n)));
  }
  const fftw::Plan& fft = fftw::plan_for(fftw::Transform::complex_forward, c.len);
  std::fill(fft.spectrum, fft.spectrum + c.len, cd(0.0));
  fft.spectrum[0] = std::conj(c.w[0]);
  for (std::size_t t = 1; t < n; ++t) fft.spectrum[t] = fft.spectrum[c.len - t] = std::conj(c.w[t]);
  fft.execute();
  c.conj_w_spectrum.assign(fft.spectrum, fft.spectrum + c.len);
  return c;
}

// In place: the DFT of v (sign -1) or its unnormalised inverse (sign +1).
void dft(std::vector<cd>& v, const Chirp& c) {
  const std::size_t n = v.size();
  const fftw::Plan& forward = fftw::plan_for(fftw::Transform::complex_forward, c.len);
  const fftw::Plan& backward = fftw::plan_for(fftw::Transform::complex_backward, c.len);
  cd* a = forward.spectrum;
  for (std::size_t j = 0; j < n; ++j) a[j] = v[j] * c.w[j];
  std::fill(a + n, a + c.len, cd(0.0));
  forward.execute();
  for (std::size_t k = 0; k < c.len; ++k) backward.spectrum[k] = a[k] * c.conj_w_spectrum[k];
  backward.execute();
  const double scale = 1.0 / static_cast<double>(c.len);
  for (std::size_t k = 0; k < n; ++k) v[k] = backward.spectrum[k] * c.w[k] * scale;
}

void check(std::size_t a, std::size_t b) {
  if (a != b || a == 0) throw std::invalid_argument("dct: input and output must have the same size >= 1");
}

}  // namespace

void dct2(std::span<const double> x, std::span<double> y) {
  check(x.size(), y.size());
  const std::size_t n = x.size(), half = (n + 1) / 2;
  std::vector<cd> v(n);
  for (std::size_t k = 0; k < half; ++k) v[k] = x[2 * k];
  for (std::size_t k = 0; 2 * k + 1 < n; ++k) v[n - 1 - k] = x[2 * k + 1];
  const Chirp& c = chirp(n, -1);
  dft(v, c);
  for (std::size_t k = 0; k < n; ++k) y[k] = 2.0 * (c.twiddle[k] * v[k]).real();
}

void dct3(std::span<const double> y, std::span<double> x) {
  check(y.size(), x.size());
  const std::size_t n = y.size(), half = (n + 1) / 2;
  const Chirp& c = chirp(n, +1);
  std::vector<cd> v(n);
  for (std::size_t k = 0; k < n; ++k) v[k] = c.twiddle[k] * cd(y[k], k == 0 ? 0.0 : -y[n - k]);
  dft(v, c);
  for (std::size_t m = 0; m < half; ++m) x[2 * m] = v[m].real();
  for (std::size_t m = 0; 2 * m + 1 < n; ++m) x[2 * m + 1] = v[n - 1 - m].real();
}

}  // namespace roadfleet::dct
