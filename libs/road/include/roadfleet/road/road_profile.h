#pragma once
// A road elevation profile sampled on a uniform chainage grid.
#include <cstddef>
#include <vector>

namespace roadfleet {

struct RoadProfile {
  double start_m = 0.0;              ///< chainage of elevation_m[0]
  double spacing_m = 0.0;            ///< > 0, distance between samples
  std::vector<double> elevation_m;   ///< elevation at start_m + i * spacing_m

  std::size_t size() const { return elevation_m.size(); }
  double chainage_m(std::size_t i) const { return start_m + static_cast<double>(i) * spacing_m; }
  /// Chainage of the last sample (start_m if empty).
  double end_m() const { return elevation_m.empty() ? start_m : chainage_m(elevation_m.size() - 1); }
  double length_m() const { return end_m() - start_m; }
  std::vector<double> chainages_m() const;

  /// Elevation by linear interpolation between the two neighbouring samples. Throws
  /// std::out_of_range (naming the chainage and the covered range) outside
  /// [start_m, end_m] beyond a rounding tolerance of 1e-9 spacing.
  double at(double chainage_m) const;
};

}  // namespace roadfleet
