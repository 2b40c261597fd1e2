#include "roadfleet/inverse/chainage_mapping.h"

#include <algorithm>
#include <stdexcept>

#include "roadfleet/signal/resample.h"

namespace roadfleet {

std::vector<double> resample_on_chainage(std::span<const double> chainage_m, std::span<const double> values,
                                         std::span<const double> grid_m) {
  if (chainage_m.size() != values.size()) throw std::invalid_argument("resample_on_chainage: size mismatch");
  if (chainage_m.size() >= 2 && chainage_m.back() < chainage_m.front()) {
    std::vector<double> c(chainage_m.rbegin(), chainage_m.rend()), v(values.rbegin(), values.rend());
    return interpolate_linear(c, v, grid_m);
  }
  return interpolate_linear(chainage_m, values, grid_m);
}

std::vector<double> rear_axle_chainage(std::span<const double> front_chainage_m, double wheelbase_m, int direction) {
  std::vector<double> c(front_chainage_m.begin(), front_chainage_m.end());
  for (double& x : c) x -= direction * wheelbase_m;
  return c;
}

}  // namespace roadfleet
