#include "roadfleet/road/iso8608.h"

#include <unsupported/Eigen/FFT>
#include <bit>
#include <cctype>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <stdexcept>

namespace roadfleet {

namespace {
int index_of(Iso8608Class c) {
  const int i = static_cast<int>(c);
  if (i < 0 || i >= kIso8608ClassCount) throw std::invalid_argument("Iso8608Class out of range: " + std::to_string(i));
  return i;
}
}  // namespace

double iso8608_gd_n0_m3(Iso8608Class c) { return 16e-6 * std::pow(4.0, index_of(c)); }

Iso8608Bounds iso8608_bounds_m3(Iso8608Class c) {
  const double gm = iso8608_gd_n0_m3(c);
  return {gm / 2, gm * 2};
}

Iso8608Class iso8608_class_from_gd(double gd_n0_m3) {
  if (!std::isfinite(gd_n0_m3) || !(gd_n0_m3 > 0))
    throw std::invalid_argument("iso8608_class_from_gd: Gd(n0) must be finite and > 0, got " + std::to_string(gd_n0_m3));
  for (int i = 0; i < kIso8608ClassCount - 1; ++i)
    if (gd_n0_m3 <= iso8608_bounds_m3(static_cast<Iso8608Class>(i)).upper_m3) return static_cast<Iso8608Class>(i);
  return Iso8608Class::H;
}

double iso8608_gd_m3(double gd_n0_m3, double n_cycles_per_m, double waviness) {
  return gd_n0_m3 * std::pow(n_cycles_per_m / kIso8608N0_cycles_per_m, -waviness);
}

char to_char(Iso8608Class c) { return static_cast<char>('A' + index_of(c)); }
std::string to_string(Iso8608Class c) { return std::string(1, to_char(c)); }

Iso8608Class parse_iso8608_class(std::string_view text) {
  std::size_t b = 0, e = text.size();
  while (b < e && std::isspace(static_cast<unsigned char>(text[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(text[e - 1]))) --e;
  const std::string_view t = text.substr(b, e - b);
  if (t.size() == 1) {
    const char u = static_cast<char>(std::toupper(static_cast<unsigned char>(t[0])));
    if (u >= 'A' && u <= 'H') return static_cast<Iso8608Class>(u - 'A');
  }
  throw std::invalid_argument("ISO 8608 class must be one letter A..H, got '" + std::string(text) + "'");
}

RoadProfile generate_iso8608_profile(Iso8608Class c, double length_m, double spacing_m, std::uint64_t seed,
                                     const Iso8608Options& o) {
  if (!(length_m > 0) || !std::isfinite(length_m))
    throw std::invalid_argument("generate_iso8608_profile: length_m must be > 0, got " + std::to_string(length_m));
  if (!(spacing_m > 0) || !std::isfinite(spacing_m))
    throw std::invalid_argument("generate_iso8608_profile: spacing_m must be > 0, got " + std::to_string(spacing_m));
  const double gd0 = o.gd_n0_m3 > 0 ? o.gd_n0_m3 : iso8608_gd_n0_m3(c);
  const double n_lo = o.min_frequency_cycles_per_m;
  const double n_hi = o.max_frequency_cycles_per_m > 0 ? o.max_frequency_cycles_per_m : 0.5 / spacing_m;
  if (!(n_lo > 0) || !(n_hi > n_lo))
    throw std::invalid_argument("generate_iso8608_profile: need 0 < min_frequency < max_frequency, got [" +
                                std::to_string(n_lo) + ", " + std::to_string(n_hi) + "] cycles/m");

  const std::size_t n = static_cast<std::size_t>(std::floor(length_m / spacing_m + 1e-9)) + 1;
  const std::size_t nfft = std::max<std::size_t>(16, std::bit_ceil(2 * n));
  const double dn = 1.0 / (static_cast<double>(nfft) * spacing_m);

  // Inverse DFT x_j = (1/N) sum_k X_k e^{2 pi i k j / N}: a conjugate pair X_k, X_{N-k}
  // with |X_k| = N A_k / 2 gives A_k cos(2 pi k dn x_j + phi_k).
  std::vector<std::complex<double>> spec(nfft, {0.0, 0.0});
  std::mt19937_64 rng(seed);
  bool any = false;
  for (std::size_t k = 1; k < nfft / 2; ++k) {
    const double nk = static_cast<double>(k) * dn;
    if (nk < n_lo || nk > n_hi) continue;
    const double phi = 2 * std::numbers::pi * static_cast<double>(rng() >> 11) * 0x1.0p-53;
    const double amp = std::sqrt(2 * iso8608_gd_m3(gd0, nk, o.waviness) * dn);
    spec[k] = std::polar(0.5 * static_cast<double>(nfft) * amp, phi);
    spec[nfft - k] = std::conj(spec[k]);
    any = true;
  }
  if (!any)
    throw std::invalid_argument("generate_iso8608_profile: no frequency component falls in the band [" +
                                std::to_string(n_lo) + ", " + std::to_string(n_hi) + "] cycles/m");
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> time;
  fft.inv(time, spec);
  RoadProfile p;
  p.start_m = o.start_m;
  p.spacing_m = spacing_m;
  p.elevation_m.resize(n);
  for (std::size_t i = 0; i < n; ++i) p.elevation_m[i] = time[i].real();
  return p;
}

}  // namespace roadfleet
