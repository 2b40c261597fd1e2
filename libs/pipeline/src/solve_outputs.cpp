#include "roadfleet/pipeline/solve_outputs.h"

#include <cmath>

#include "roadfleet/vehicle/vehicle_parameters.h"

namespace roadfleet {

SectionExport to_section_export(const SectionResult& r) {
  SectionExport e;
  e.section_id = r.section.section_id;
  e.road_id = r.section.road_id;
  e.direction = std::string(to_string(r.section.direction));
  e.start_m = r.reported_start_m();
  e.end_m = r.reported_end_m();
  e.n_passes = r.n_passes;
  e.n_vehicles = r.n_vehicles;
  e.vehicle_ids = r.vehicle_ids;
  e.status = to_string(r.status);
  e.objective = r.objective;
  e.solve_seconds = r.solve_seconds;
  for (const auto& a : r.alignments) e.alignment_offsets_m.push_back(a.offset_m);
  e.message = r.message;
  if (!r.has_profile()) return e;
  e.iri_m_per_km = r.iri_m_per_km;
  e.iri_low_m_per_km = r.iri_interval.low_m_per_km;
  e.iri_high_m_per_km = r.iri_interval.high_m_per_km;
  e.flags = r.flags;
  e.gd_n0_m3 = r.gd_n0_m3;
  if (std::isfinite(r.gd_n0_m3)) e.iso8608_class = to_string(r.iso_class);
  e.chainage_m = r.chainage_m;
  e.elevation_m = r.elevation_m;
  e.spread_m = r.spread_m;
  e.pass_profiles_m = r.pass_profiles_m;
  e.pass_spread_rms_m = spread_rms_m(r.spread_m);
  return e;
}

VehicleExport to_vehicle_export(const VehicleCalibration& c) {
  VehicleExport e;
  e.vehicle_id = c.vehicle_id;
  e.model = std::string(to_string(c.model));
  auto [names, values] = named_parameters(c.parameters);
  e.parameter_names = std::move(names);
  e.parameters = std::move(values);
  e.n_sections = c.n_sections;
  e.objective = c.objective;
  e.known = c.known;
  return e;
}

ExportSummary write_solve_outputs(const std::filesystem::path& out, const RoadNetwork& net, const SolveReport& report,
                                  const CalibrationBook& book) {
  std::vector<SectionExport> sections;
  sections.reserve(report.sections.size());
  for (const auto& r : report.sections) sections.push_back(to_section_export(r));
  std::vector<VehicleExport> vehicles;
  for (const auto& c : book.all()) vehicles.push_back(to_vehicle_export(c));
  return write_export(out, sections, vehicles, &net);
}

}  // namespace roadfleet
