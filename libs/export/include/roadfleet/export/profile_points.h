#pragma once
// Profile points with positions, for GIS: one CSV row per profile sample,
//   section_id,chainage_m,lat_deg,lon_deg,elevation_m
// lat/lon (WGS84, degrees, %.8f: ~1 mm) from the road geometry at the sample's chainage
// (geo point_at_chainage: the road's centreline; a `rev` lane's points lie on the same
// line, chainage increasing in vertex order as for `fwd`); elevation_m as in the run (a
// road's sections joined with their datums matched, profile_run.h), %.10g.
// Loads as a point layer (e.g. QGIS "delimited text", X = lon_deg, Y = lat_deg).
#include <iosfwd>
#include <span>
#include <string>

#include "roadfleet/export/profile_run.h"
#include "roadfleet/geo/road_network.h"

namespace roadfleet {

/// Header line and one row per sample of each run; every run must be of `road`. Throws
/// std::invalid_argument if a run's road_id is not road.road_id.
void write_profile_points_csv(const Road& road, std::span<const ProfileRun> runs, std::ostream& out);
std::string profile_points_csv(const Road& road, std::span<const ProfileRun> runs);

}  // namespace roadfleet
