#include "roadfleet/road/tyre_patch.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace roadfleet {

namespace {

// Integral of the linear interpolant through (x, y) over [a, b] inside [x0, x_last];
// j is an interval index with x[j] <= a (advanced as needed).
double integrate_linear(std::span<const double> x, std::span<const double> y, double a, double b, std::size_t j) {
  const std::size_t last = x.size() - 1;
  while (j + 1 < last && x[j + 1] <= a) ++j;
  double sum = 0;
  for (; j < last && x[j] < b; ++j) {
    const double lo = std::max(a, x[j]), hi = std::min(b, x[j + 1]);
    if (hi <= lo) continue;
    const double s = (y[j + 1] - y[j]) / (x[j + 1] - x[j]);
    sum += (hi - lo) * (y[j] + s * (0.5 * (lo + hi) - x[j]));
  }
  return sum;
}

}  // namespace

std::vector<double> moving_average(std::span<const double> x, std::span<const double> y, double window_m) {
  if (x.size() != y.size())
    throw std::invalid_argument("moving_average: " + std::to_string(x.size()) + " chainages but " +
                                std::to_string(y.size()) + " elevations");
  if (!(window_m >= 0)) throw std::invalid_argument("moving_average: window_m must be >= 0, got " + std::to_string(window_m));
  for (std::size_t i = 1; i < x.size(); ++i)
    if (!(x[i] > x[i - 1]))
      throw std::invalid_argument("moving_average: chainage not strictly increasing at index " + std::to_string(i));
  std::vector<double> out(y.begin(), y.end());
  if (x.size() < 3 || window_m <= 0) return out;
  const double half = 0.5 * window_m;
  std::size_t lo = 0;  // interval index with x[lo] <= x_i - h
  for (std::size_t i = 1; i + 1 < x.size(); ++i) {
    const double h = std::min({half, x[i] - x.front(), x.back() - x[i]});
    if (!(h > 0)) continue;
    const double a = x[i] - h, b = x[i] + h;
    while (lo + 1 < x.size() && x[lo + 1] <= a) ++lo;
    out[i] = integrate_linear(x, y, a, b, lo) / (b - a);
  }
  return out;
}

std::vector<double> moving_average(std::span<const double> elevation_m, double spacing_m, double window_m) {
  if (!(spacing_m > 0)) throw std::invalid_argument("moving_average: spacing_m must be > 0, got " + std::to_string(spacing_m));
  std::vector<double> x(elevation_m.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = spacing_m * static_cast<double>(i);
  if (window_m <= spacing_m) return {elevation_m.begin(), elevation_m.end()};
  return moving_average(x, elevation_m, window_m);
}

RoadProfile tyre_patch_filter(const RoadProfile& profile, double patch_length_m) {
  RoadProfile out = profile;
  out.elevation_m = moving_average(profile.elevation_m, profile.spacing_m, patch_length_m);
  return out;
}

}  // namespace roadfleet
