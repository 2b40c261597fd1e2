#include "roadfleet/inverse/inverse_options.h"

#include <algorithm>
#include <cmath>

namespace roadfleet {

std::size_t settling_samples(const InverseOptions& options, double dt_s) {
  return options.settle_time_s > 0 ? static_cast<std::size_t>(std::ceil(options.settle_time_s / dt_s)) : 0;
}

void mark_settling(const InverseOptions& options, double dt_s, std::span<double> profile_m) {
  const std::size_t n = std::min(settling_samples(options, dt_s), profile_m.size());
  std::fill_n(profile_m.begin(), n, NAN);
}

}  // namespace roadfleet
