#include "roadfleet/export/from_store.h"

namespace roadfleet {

SectionExport to_section_export(const SectionProfileRecord& r) {
  SectionExport e;
  e.section_id = r.section_id;
  e.road_id = r.road_id;
  e.direction = r.direction;
  e.start_m = r.start_m;
  e.end_m = r.end_m;
  e.n_passes = r.n_passes;
  e.n_vehicles = r.n_vehicles;
  e.vehicle_ids = r.vehicle_ids;
  e.revision = r.revision;
  e.updated_unix_ns = r.updated_unix_ns;
  if (r.elevations_m.empty()) return e;
  e.iri_m_per_km = r.iri_m_per_km;
  e.iri_low_m_per_km = r.iri_low_m_per_km;
  e.iri_high_m_per_km = r.iri_high_m_per_km;
  e.flags = r.flags;
  e.iso8608_class = r.iso8608_class;
  e.elevation_m = r.elevations_m;
  e.chainage_m.resize(r.elevations_m.size());
  for (std::size_t k = 0; k < e.chainage_m.size(); ++k) e.chainage_m[k] = r.start_m + r.spacing_m * static_cast<double>(k);
  e.spread_m = r.pass_spread_m;
  e.pass_spread_rms_m = r.pass_spread_rms_m;
  return e;
}

VehicleExport to_vehicle_export(const VehicleCalibrationRecord& r) {
  VehicleExport e;
  e.vehicle_id = r.vehicle_id;
  e.model = r.model;
  e.parameter_names = r.parameter_names;
  e.parameters = r.parameters;
  e.n_sections = r.n_sections;
  e.objective = r.objective;
  e.revision = r.revision;
  e.updated_unix_ns = r.updated_unix_ns;
  return e;
}

}  // namespace roadfleet
