#include "roadfleet/roughness/iri_filtered_correlation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace roadfleet {
namespace {

// Golden Car output of elevations on the uniform grid, run in the direction of travel,
// returned in grid (chainage) order.
std::vector<double> filtered(std::vector<double> elevation_m, double spacing_m, bool reverse, const IriOptions& o) {
  if (reverse) std::reverse(elevation_m.begin(), elevation_m.end());
  std::vector<double> d(elevation_m.size());
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = static_cast<double>(i) * spacing_m;
  std::vector<double> out = iri_filtered_slope(d, elevation_m, o);
  if (reverse) std::reverse(out.begin(), out.end());
  return out;
}

}  // namespace

IriFilteredCorrelation iri_filtered_correlation(std::span<const double> x, std::span<const double> y,
                                                const RoadProfile& reference, bool reverse,
                                                const IriFilteredCorrelationOptions& o) {
  if (x.size() != y.size() || x.size() < 2)
    throw std::invalid_argument("iri_filtered_correlation: need >= 2 samples of chainage and elevation");
  if (!(o.spacing_m > 0) || !(o.max_offset_m >= 0))
    throw std::invalid_argument("iri_filtered_correlation: need spacing_m > 0 and max_offset_m >= 0");
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]) || (i > 0 && !(x[i] > x[i - 1])))
      throw std::invalid_argument("iri_filtered_correlation: chainage not strictly increasing or non-finite at index " +
                                  std::to_string(i));
  if (reference.size() < 2 || !(reference.spacing_m > 0))
    throw std::invalid_argument("iri_filtered_correlation: reference profile empty or spacing <= 0");
  const double h = o.spacing_m;
  const auto n = static_cast<std::size_t>(std::floor((x.back() - x.front()) / h + 1e-9)) + 1;
  if (n < 3) throw std::invalid_argument("iri_filtered_correlation: estimate shorter than two grid steps");

  std::vector<double> grid(n), a(n);
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    grid[i] = x.front() + static_cast<double>(i) * h;
    while (j + 2 < x.size() && x[j + 1] < grid[i]) ++j;
    const double f = std::clamp((grid[i] - x[j]) / (x[j + 1] - x[j]), 0.0, 1.0);
    a[i] = y[j] + f * (y[j + 1] - y[j]);
  }
  const std::vector<double> fa = filtered(std::move(a), h, reverse, o.iri);
  double saa = 0;
  for (double v : fa) saa += v * v;

  const double tol = 1e-9 * reference.spacing_m;
  const int steps = static_cast<int>(std::floor(o.max_offset_m / h + 1e-9));
  IriFilteredCorrelation best{-2.0, 0.0};
  bool any = false;
  std::vector<double> b(n);
  for (int k = -steps; k <= steps; ++k) {
    const double d = k * h;
    if (grid.front() + d < reference.start_m - tol || grid.back() + d > reference.end_m() + tol) continue;
    for (std::size_t i = 0; i < n; ++i)
      b[i] = reference.at(std::clamp(grid[i] + d, reference.start_m, reference.end_m()));
    const std::vector<double> fb = filtered(b, h, reverse, o.iri);
    double sab = 0, sbb = 0;
    for (std::size_t i = 0; i < n; ++i) {
      sab += fa[i] * fb[i];
      sbb += fb[i] * fb[i];
    }
    const double rho = saa + sbb > 0 ? 2 * sab / (saa + sbb) : 0.0;
    // Ties (flat profiles) go to the smallest |d|.
    if (!any || rho > best.rho + 1e-15 || (std::abs(rho - best.rho) <= 1e-15 && std::abs(d) < std::abs(best.best_offset_m))) {
      best = {rho, d};
      any = true;
    }
  }
  if (!any)
    throw std::invalid_argument("iri_filtered_correlation: the reference [" + std::to_string(reference.start_m) + ", " +
                                std::to_string(reference.end_m()) + "] m does not cover the estimate [" +
                                std::to_string(x.front()) + ", " + std::to_string(x.back()) + "] m at any offset");
  return best;
}

}  // namespace roadfleet
