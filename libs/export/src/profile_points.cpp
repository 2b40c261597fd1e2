#include "roadfleet/export/profile_points.h"

#include <cstdio>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace roadfleet {

void write_profile_points_csv(const Road& road, std::span<const ProfileRun> runs, std::ostream& out) {
  for (const auto& run : runs)
    if (run.road_id != road.road_id)
      throw std::invalid_argument("profile points: run of road " + run.road_id + " written for road " + road.road_id);
  out << "section_id,chainage_m,lat_deg,lon_deg,elevation_m\n";
  char line[200];
  for (const auto& run : runs)
    for (std::size_t k = 0; k < run.size(); ++k) {
      const double x = run.chainage_at(k);
      const GeoPoint p = point_at_chainage(road, x);
      std::snprintf(line, sizeof line, ",%.10g,%.8f,%.8f,%.10g\n", x, p.lat_deg, p.lon_deg, run.elevation_m[k]);
      out << run.section_at(k) << line;
    }
}

std::string profile_points_csv(const Road& road, std::span<const ProfileRun> runs) {
  std::ostringstream o;
  write_profile_points_csv(road, runs, o);
  return o.str();
}

}  // namespace roadfleet
