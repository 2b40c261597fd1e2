#include "dct.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

#include "fft_plans.h"

namespace roadfleet::dct {
namespace {

using cd = std::complex<double>;

// What a DFT of m points needs besides the data, per direction (sign -1 forward, +1
// backward): the chirp w_t = e^(sign i pi t^2 / m) and the transform of its conjugate over
// the FFT-friendly length L >= 2m - 1 (fft_plans.h). For a DCT of n points: the quarter-sample twiddles
// e^(sign i pi k / 2n) (k < n) and, n even, the half-length unpacking twiddles
// e^(sign 2 pi i k / n) (k < n / 2).
struct Chirp {
  std::size_t len = 0;
  std::vector<cd> w, conj_w_spectrum, quarter, half;
};

// The DFT of the DCT of n points: one of n / 2 complex points for even n (two real
// sequences packed as one complex one), of n otherwise.
std::size_t dft_size(std::size_t n) { return n % 2 == 0 ? n / 2 : n; }

const Chirp& chirp(std::size_t n, int sign) {
  // A thread meets a few lengths at a time (a section's grid, its windows, a pass).
  constexpr std::size_t kMaxChirps = 8;
  thread_local std::map<std::pair<std::size_t, int>, Chirp> chirps;
  const auto key = std::pair{n, sign};
  if (auto it = chirps.find(key); it != chirps.end()) return it->second;
  if (chirps.size() >= kMaxChirps) chirps.clear();
  Chirp& c = chirps[key];
  const std::size_t m = dft_size(n);
  c.len = fft::fast_length_at_least(2 * m - 1);
  c.w.resize(m);
  for (std::size_t t = 0; t < m; ++t) {
    const auto t2 = static_cast<unsigned long long>(t) * t % (2ull * m);  // t^2 mod 2m: exact phase
    c.w[t] = std::polar(1.0, sign * M_PI * static_cast<double>(t2) / static_cast<double>(m));
  }
  const double nn = static_cast<double>(n);
  c.quarter.resize(n);
  for (std::size_t k = 0; k < n; ++k) c.quarter[k] = std::polar(1.0, sign * M_PI * static_cast<double>(k) / (2.0 * nn));
  if (m < n) {
    c.half.resize(m);
    for (std::size_t k = 0; k < m; ++k) c.half[k] = std::polar(1.0, sign * 2.0 * M_PI * static_cast<double>(k) / nn);
  }
  fft::Plan& forward = fft::plan_for(fft::Transform::complex_forward, c.len);
  std::fill(forward.spectrum, forward.spectrum + c.len, cd(0.0));
  forward.spectrum[0] = std::conj(c.w[0]);
  for (std::size_t t = 1; t < m; ++t) forward.spectrum[t] = forward.spectrum[c.len - t] = std::conj(c.w[t]);
  forward.execute();
  c.conj_w_spectrum.assign(forward.spectrum, forward.spectrum + c.len);
  return c;
}

// In place: the DFT of v (the chirp's sign -1) or its unnormalised inverse (sign +1).
void dft(std::vector<cd>& v, const Chirp& c) {
  const std::size_t m = v.size();
  fft::Plan& forward = fft::plan_for(fft::Transform::complex_forward, c.len);
  fft::Plan& backward = fft::plan_for(fft::Transform::complex_backward, c.len);
  cd* a = forward.spectrum;
  for (std::size_t j = 0; j < m; ++j) a[j] = v[j] * c.w[j];
  std::fill(a + m, a + c.len, cd(0.0));
  forward.execute();
  for (std::size_t k = 0; k < c.len; ++k) backward.spectrum[k] = a[k] * c.conj_w_spectrum[k];
  backward.execute();
  const double scale = 1.0 / static_cast<double>(c.len);
  for (std::size_t k = 0; k < m; ++k) v[k] = backward.spectrum[k] * c.w[k] * scale;
}

// The DFT V (n points) of the real sequence v. Even n: z_j = v_2j + i v_2j+1 transformed
// at n / 2 points gives V_k = E_k + e^(-2 pi i k / n) O_k and V_(k + n/2) = E_k - ...,
// E_k = (Z_k + Z*_(n/2-k)) / 2, O_k = (Z_k - Z*_(n/2-k)) / 2i.
std::vector<cd> real_dft(const std::vector<double>& v, const Chirp& c) {
  const std::size_t n = v.size(), m = dft_size(n);
  std::vector<cd> z(m);
  if (m == n) {
    for (std::size_t j = 0; j < n; ++j) z[j] = v[j];
    dft(z, c);
    return z;
  }
  for (std::size_t j = 0; j < m; ++j) z[j] = cd(v[2 * j], v[2 * j + 1]);
  dft(z, c);
  std::vector<cd> out(n);
  for (std::size_t k = 0; k < m; ++k) {
    const cd zc = std::conj(z[(m - k) % m]);
    const cd e = 0.5 * (z[k] + zc), o = cd(0.0, -0.5) * (z[k] - zc);
    out[k] = e + c.half[k] * o;
    out[k + m] = e - c.half[k] * o;
  }
  return out;
}

// The unnormalised inverse DFT v (n points, real) of a Hermitian W. Even n: v_2j and
// v_2j+1 are the inverse transforms at n / 2 points of A_k = W_k + W_(k+n/2) and
// B_k = (W_k - W_(k+n/2)) e^(2 pi i k / n); both real, so one transform of A + i B.
std::vector<double> real_inverse_dft(std::vector<cd>& W, const Chirp& c) {
  const std::size_t n = W.size(), m = dft_size(n);
  std::vector<double> v(n);
  if (m == n) {
    dft(W, c);
    for (std::size_t j = 0; j < n; ++j) v[j] = W[j].real();
    return v;
  }
  std::vector<cd> z(m);
  for (std::size_t k = 0; k < m; ++k) z[k] = (W[k] + W[k + m]) + cd(0.0, 1.0) * ((W[k] - W[k + m]) * c.half[k]);
  dft(z, c);
  for (std::size_t j = 0; j < m; ++j) v[2 * j] = z[j].real(), v[2 * j + 1] = z[j].imag();
  return v;
}

void check(std::size_t a, std::size_t b) {
  if (a != b || a == 0) throw std::invalid_argument("dct: input and output must have the same size >= 1");
}

}  // namespace

void dct2(std::span<const double> x, std::span<double> y) {
  check(x.size(), y.size());
  const std::size_t n = x.size(), half = (n + 1) / 2;
  std::vector<double> v(n);
  for (std::size_t k = 0; k < half; ++k) v[k] = x[2 * k];
  for (std::size_t k = 0; 2 * k + 1 < n; ++k) v[n - 1 - k] = x[2 * k + 1];
  const Chirp& c = chirp(n, -1);
  const std::vector<cd> V = real_dft(v, c);
  for (std::size_t k = 0; k < n; ++k) y[k] = 2.0 * (c.quarter[k] * V[k]).real();
}

void dct3(std::span<const double> y, std::span<double> x) {
  check(y.size(), x.size());
  const std::size_t n = y.size(), half = (n + 1) / 2;
  const Chirp& c = chirp(n, +1);
  std::vector<cd> W(n);
  for (std::size_t k = 0; k < n; ++k) W[k] = c.quarter[k] * cd(y[k], k == 0 ? 0.0 : -y[n - k]);
  const std::vector<double> v = real_inverse_dft(W, c);
  for (std::size_t m = 0; m < half; ++m) x[2 * m] = v[m];
  for (std::size_t m = 0; 2 * m + 1 < n; ++m) x[2 * m + 1] = v[n - 1 - m];
}

}  // namespace roadfleet::dct
