#include "roadfleet/optim/truncated_normal.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace roadfleet {

double TruncatedNormalSampler::operator()(double mean, double std, double lower, double upper) {
  if (std::isnan(mean) || std::isnan(std) || std::isnan(lower) || std::isnan(upper))
    throw std::invalid_argument("TruncatedNormalSampler: NaN argument");
  if (lower > upper)
    throw std::invalid_argument("TruncatedNormalSampler: lower " + std::to_string(lower) + " > upper " +
                                std::to_string(upper));
  if (std < 0) throw std::invalid_argument("TruncatedNormalSampler: std " + std::to_string(std) + " < 0");
  if (std == 0 || lower == upper || !std::isfinite(std)) return std::clamp(mean, lower, upper);
  const double a = (lower - mean) / std;
  const double b = (upper - mean) / std;
  const double z = standard_truncated(a, b);
  return std::clamp(mean + std * z, lower, upper);
}

double TruncatedNormalSampler::standard_truncated(double a, double b) {
  if (a > 0) return right_tail(a, b);
  if (b < 0) return -right_tail(-b, -a);
  if (b - a >= 1.5) {
    // Acceptance is Phi(b) - Phi(a) >= Phi(1.5) - Phi(0) = 0.433 in the worst case.
    for (;;) {
      const double z = normal_(rng_);
      if (z >= a && z <= b) return z;
    }
  }
  // Narrow interval around 0: uniform proposal, density ratio exp(-z^2/2) <= 1.
  for (;;) {
    const double z = a + (b - a) * uniform01();
    if (uniform01() <= std::exp(-0.5 * z * z)) return z;
  }
}

double TruncatedNormalSampler::right_tail(double a, double b) {
  // Robert (1995), "Simulation of truncated normal variables", Statistics and Computing 5.
  const double lambda = 0.5 * (a + std::sqrt(a * a + 4.0));
  if (b - a <= 1.0 / lambda) {
    for (;;) {
      const double z = a + (b - a) * uniform01();
      if (uniform01() <= std::exp(0.5 * (a * a - z * z))) return z;
    }
  }
  for (;;) {
    const double z = a - std::log1p(-uniform01()) / lambda;  // a + Exp(lambda); 1 - U in (0, 1]
    if (z > b) continue;
    const double r = z - lambda;
    if (uniform01() <= std::exp(-0.5 * r * r)) return z;
  }
}

}  // namespace roadfleet
