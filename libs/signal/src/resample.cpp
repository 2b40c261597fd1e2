#include "roadfleet/signal/resample.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace roadfleet {

std::vector<double> interpolate_linear(std::span<const double> x, std::span<const double> y,
                                       std::span<const double> x_out) {
  if (x.size() != y.size()) throw std::invalid_argument("interpolate_linear: x and y differ in length");
  std::vector<double> out(x_out.size(), NAN);
  if (x.size() < 2) return out;
  const std::ptrdiff_t last = static_cast<std::ptrdiff_t>(x.size()) - 2;
  for (std::size_t i = 0; i < x_out.size(); ++i) {
    const double q = x_out[i];
    if (!(q >= x.front() && q <= x.back())) continue;
    const std::size_t j = static_cast<std::size_t>(
        std::clamp<std::ptrdiff_t>(std::upper_bound(x.begin(), x.end(), q) - x.begin() - 1, 0, last));
    const double w = (q - x[j]) / (x[j + 1] - x[j]);
    out[i] = y[j] + w * (y[j + 1] - y[j]);
  }
  return out;
}

std::vector<double> uniform_grid(double start, double spacing, std::size_t count) {
  std::vector<double> g(count);
  for (std::size_t i = 0; i < count; ++i) g[i] = start + static_cast<double>(i) * spacing;
  return g;
}

}  // namespace roadfleet
