#include "roadfleet/signal/noise_power.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "dct.h"
#include "roadfleet/signal/statistics.h"

namespace roadfleet {

std::vector<double> subtract_noise_power(std::span<const double> profile_m, std::span<const double> noise_draw_m,
                                         const NoisePowerOptions& options) {
  if (profile_m.size() != noise_draw_m.size())
    throw std::invalid_argument("subtract_noise_power: the profile and the noise draw differ in length");
  if (!(options.max_noise_fraction >= 0 && options.max_noise_fraction < 1))
    throw std::invalid_argument("subtract_noise_power: max_noise_fraction must be in [0, 1)");
  const std::size_t n = profile_m.size();
  std::vector<double> out(profile_m.begin(), profile_m.end());
  if (n < 4 || std::all_of(noise_draw_m.begin(), noise_draw_m.end(), [](double v) { return v == 0.0; })) return out;
  std::vector<double> x(n), z(n);
  dct::dct2(profile_m, x);
  dct::dct2(noise_draw_m, z);
  // Prefix sums of the powers: an octave's sum in O(1) per bin.
  std::vector<double> cx(n + 1, 0.0), cz(n + 1, 0.0);
  for (std::size_t k = 0; k < n; ++k) cx[k + 1] = cx[k] + x[k] * x[k], cz[k + 1] = cz[k] + z[k] * z[k];
  for (std::size_t k = 1; k < n; ++k) {
    const double kd = static_cast<double>(k);
    const auto lo = static_cast<std::size_t>(std::max(1.0, std::floor(kd / std::numbers::sqrt2)));
    const auto hi = std::min(n - 1, static_cast<std::size_t>(std::ceil(kd * std::numbers::sqrt2)));
    const double power = cx[hi + 1] - cx[lo], noise = cz[hi + 1] - cz[lo];
    if (!(power > 0)) continue;
    x[k] *= std::sqrt(1.0 - std::min(noise / power, options.max_noise_fraction));
  }
  dct::dct3(x, out);
  const double scale = 1.0 / (2.0 * static_cast<double>(n));
  for (double& v : out) v *= scale;
  return out;
}

std::vector<double> match_pass_power(std::span<const double> profile_m, std::span<const std::vector<double>> passes_m,
                                     std::span<const std::vector<double>> pass_noise_draws_m,
                                     const NoisePowerOptions& options, const PassPowerOptions& pass_options) {
  const std::size_t n = profile_m.size(), P = passes_m.size();
  if (P != pass_noise_draws_m.size()) throw std::invalid_argument("match_pass_power: one noise draw per pass expected");
  if (!(pass_options.weight >= 0 && pass_options.weight <= 1))
    throw std::invalid_argument("match_pass_power: weight must be in [0, 1]");
  for (std::size_t p = 0; p < P; ++p)
    if (passes_m[p].size() != n || pass_noise_draws_m[p].size() != n)
      throw std::invalid_argument("match_pass_power: a pass or noise draw differs in length from the profile");
  std::vector<double> out(profile_m.begin(), profile_m.end());
  if (n < 4 || P == 0 || pass_options.weight == 0) return out;
  // Prefix sums of the profile's power and of each pass's net power (its power less its
  // draw's): an octave's sum in O(1) per bin and pass.
  std::vector<double> x(n), y(n), z(n), cx(n + 1, 0.0);
  std::vector<std::vector<double>> cp(P, std::vector<double>(n + 1, 0.0));
  for (std::size_t p = 0; p < P; ++p) {
    dct::dct2(passes_m[p], y);
    dct::dct2(pass_noise_draws_m[p], z);
    for (std::size_t k = 0; k < n; ++k) cp[p][k + 1] = cp[p][k] + y[k] * y[k] - z[k] * z[k];
  }
  dct::dct2(profile_m, x);
  for (std::size_t k = 0; k < n; ++k) cx[k + 1] = cx[k] + x[k] * x[k];
  const double lo_gain = std::sqrt(1.0 - options.max_noise_fraction);
  std::vector<double> octave(P);
  for (std::size_t k = 1; k < n; ++k) {
    const double kd = static_cast<double>(k);
    const auto lo = static_cast<std::size_t>(std::max(1.0, std::floor(kd / std::numbers::sqrt2)));
    const auto hi = std::min(n - 1, static_cast<std::size_t>(std::ceil(kd * std::numbers::sqrt2)));
    const double power = cx[hi + 1] - cx[lo];
    if (!(power > 0)) continue;
    for (std::size_t p = 0; p < P; ++p) octave[p] = cp[p][hi + 1] - cp[p][lo];
    const double target = median(octave);
    const double gain = std::clamp(std::sqrt(std::max(target, 0.0) / power), lo_gain, pass_options.max_gain);
    x[k] *= pass_options.weight == 1 ? gain : std::pow(gain, pass_options.weight);
  }
  dct::dct3(x, out);
  const double scale = 1.0 / (2.0 * static_cast<double>(n));
  for (double& v : out) v *= scale;
  return out;
}

}  // namespace roadfleet
