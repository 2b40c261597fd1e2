#include "roadfleet/signal/noise_power.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "dct.h"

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

}  // namespace roadfleet
