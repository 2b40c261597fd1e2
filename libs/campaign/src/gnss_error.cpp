#include "roadfleet/campaign/gnss_error.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace roadfleet {

std::vector<double> gnss_error_series(std::size_t n, GnssErrorKind kind, double sigma_m, double tau_s, double dt_s,
                                      std::mt19937_64& rng) {
  if (!(sigma_m >= 0) || !(dt_s > 0))
    throw std::invalid_argument("gnss_error_series: need sigma >= 0 and dt > 0, got sigma " + std::to_string(sigma_m) +
                                " m, dt " + std::to_string(dt_s) + " s");
  const double phi = kind == GnssErrorKind::white || !(tau_s > 0) ? 0.0 : std::exp(-dt_s / tau_s);
  const double innovation = sigma_m * std::sqrt(1.0 - phi * phi);
  std::normal_distribution<double> w(0.0, 1.0);
  std::vector<double> e(n);
  for (std::size_t k = 0; k < n; ++k) e[k] = k == 0 ? sigma_m * w(rng) : phi * e[k - 1] + innovation * w(rng);
  return e;
}

}  // namespace roadfleet
