#include "roadfleet/road/road_profile.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace roadfleet {

std::vector<double> RoadProfile::chainages_m() const {
  std::vector<double> x(elevation_m.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = chainage_m(i);
  return x;
}

double RoadProfile::at(double chainage) const {
  if (elevation_m.empty()) throw std::out_of_range("RoadProfile::at: empty profile");
  const double tol = 1e-9 * spacing_m;
  if (!(chainage >= start_m - tol && chainage <= end_m() + tol))
    throw std::out_of_range("RoadProfile::at: chainage " + std::to_string(chainage) + " m outside [" +
                            std::to_string(start_m) + ", " + std::to_string(end_m()) + "] m");
  if (elevation_m.size() == 1) return elevation_m[0];
  const double u = std::clamp((chainage - start_m) / spacing_m, 0.0, static_cast<double>(elevation_m.size() - 1));
  const std::size_t i = std::min(static_cast<std::size_t>(u), elevation_m.size() - 2);
  const double f = u - static_cast<double>(i);
  return elevation_m[i] + f * (elevation_m[i + 1] - elevation_m[i]);
}

}  // namespace roadfleet
