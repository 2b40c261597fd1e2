#include "roadfleet/simulation/measurement_noise.h"

#include <cmath>
#include <stdexcept>

#include "roadfleet/signal/statistics.h"

namespace roadfleet {

std::vector<double> add_measurement_noise(std::span<const double> signal, double snr_power_ratio,
                                          std::mt19937_64& rng) {
  if (!(snr_power_ratio > 0)) throw std::invalid_argument("add_measurement_noise: SNR must be > 0");
  std::vector<double> out(signal.begin(), signal.end());
  if (std::isinf(snr_power_ratio)) return out;
  const double e_noise = std::sqrt(variance(signal) / snr_power_ratio);  // Eq. 35
  std::normal_distribution<double> normal(0.0, 1.0);
  for (double& v : out) v += e_noise * normal(rng);  // Eq. 34
  return out;
}

}  // namespace roadfleet
