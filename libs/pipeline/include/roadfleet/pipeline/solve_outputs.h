#pragma once
// The files of `fleetctl solve` (docs/formats.md, "Offline solve"):
//   OUT/sections.csv   section_id,road_id,direction,start_m,end_m,n_passes,n_vehicles,
//                      iri_m_per_km,iso8608_class, then status,gd_n0_m3,objective,
//                      mean_spread_m,solve_seconds,alignment_offsets_m (';'-separated)
//   OUT/profiles/<section_id with / as _>.csv   chainage_m,elevation_m
//   OUT/vehicles.csv   vehicle_id,model,<parameter columns>,n_sections,objective,known
//                      (half-car columns kHalfCarParameterNames, then m_kg,k_N_per_m;
//                      empty where not applicable)
//   OUT/sections.geojson   sections as LineStrings with iri_m_per_km, n_passes,
//                      n_vehicles, iso8608_class, status
//   OUT/plots/<section_id with / as _>.svg   consensus, each pass, +-spread band
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "roadfleet/geo/road_network.h"
#include "roadfleet/pipeline/section_solver.h"

namespace roadfleet {

/// `R1/fwd/3` -> `R1_fwd_3`.
std::string section_file_stem(std::string_view section_id);

/// Writes every output; creates OUT and its subdirectories. Sections without a profile
/// appear in sections.csv (empty IRI/class) and the GeoJSON, with no profile or plot.
void write_solve_outputs(const std::filesystem::path& out, const RoadNetwork& net, const SolveReport& report,
                         const CalibrationBook& book);

/// The section's plot as an SVG document.
std::string section_plot_svg(const SectionResult& result);

}  // namespace roadfleet
