#pragma once
// Sensor noise of the paper, Eq. 34-35:
//   A_polluted = A + E_noise N(0, 1),   SNR = var(A) / E_noise^2 (a power ratio),
// so E_noise = sqrt(var(A) / SNR). SNR 100 is a realistic MEMS sensor, 10 a poor mount.
#include <cstdint>
#include <random>
#include <span>
#include <vector>

namespace roadfleet {

/// Returns signal + white Gaussian noise at the given power SNR (infinite: unchanged).
std::vector<double> add_measurement_noise(std::span<const double> signal, double snr_power_ratio,
                                          std::mt19937_64& rng);

}  // namespace roadfleet
