#include "roadfleet/services/store_records.h"

#include <cmath>
#include <limits>

#include "roadfleet/services/section_result_convert.h"

namespace roadfleet::services {
namespace {

bool all_finite(const std::vector<double>& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

}  // namespace

SectionProfileRecord to_record(const fleet::SectionProfile& s) {
  SectionProfileRecord r;
  r.section_id = s.section_id();
  r.road_id = s.road_id();
  r.direction = s.direction();
  r.start_m = s.start_m();
  r.end_m = s.end_m();
  r.spacing_m = s.spacing_m();
  r.elevations_m = s.elevations_m();
  r.pass_spread_m = s.pass_spread_m();
  r.pass_spread_rms_m = s.pass_spread_rms_m();
  r.iri_m_per_km = s.iri_m_per_km();
  r.iso8608_class = s.iso8608_class();
  r.n_vehicles = s.n_vehicles();
  r.n_passes = s.n_passes();
  r.vehicle_ids = s.vehicle_ids();
  r.revision = s.revision();
  r.updated_unix_ns = s.updated_unix_ns();
  // Both 0 is a writer that does not fill the interval (IDL default): unknown.
  const bool unset = s.iri_low_m_per_km() == 0.0 && s.iri_high_m_per_km() == 0.0;
  r.iri_low_m_per_km = unset ? std::numeric_limits<double>::quiet_NaN() : s.iri_low_m_per_km();
  r.iri_high_m_per_km = unset ? std::numeric_limits<double>::quiet_NaN() : s.iri_high_m_per_km();
  r.flags = split_flags(s.flags());
  return r;
}

fleet::SectionProfile to_dds(const SectionProfileRecord& r) {
  fleet::SectionProfile s;
  s.section_id(r.section_id);
  s.road_id(r.road_id);
  s.direction(r.direction);
  s.start_m(r.start_m);
  s.end_m(r.end_m);
  s.spacing_m(r.spacing_m);
  s.elevations_m(r.elevations_m);
  s.pass_spread_m(r.pass_spread_m);
  s.pass_spread_rms_m(r.pass_spread_rms_m);
  s.iri_m_per_km(r.iri_m_per_km);
  s.iso8608_class(r.iso8608_class);
  s.n_vehicles(r.n_vehicles);
  s.n_passes(r.n_passes);
  s.vehicle_ids(r.vehicle_ids);
  s.revision(r.revision);
  s.updated_unix_ns(r.updated_unix_ns);
  s.iri_low_m_per_km(r.iri_low_m_per_km);
  s.iri_high_m_per_km(r.iri_high_m_per_km);
  s.flags(join_flags(r.flags));
  return s;
}

VehicleCalibrationRecord to_record(const fleet::VehicleCalibration& c) {
  VehicleCalibrationRecord r;
  r.vehicle_id = c.vehicle_id();
  r.model = c.model();
  r.parameter_names = c.parameter_names();
  r.parameters = c.parameters();
  r.n_sections = c.n_sections();
  r.objective = c.objective();
  r.revision = c.revision();
  r.updated_unix_ns = c.updated_unix_ns();
  return r;
}

fleet::VehicleCalibration to_dds(const VehicleCalibrationRecord& r) {
  fleet::VehicleCalibration c;
  c.vehicle_id(r.vehicle_id);
  c.model(r.model);
  c.parameter_names(r.parameter_names);
  c.parameters(r.parameters);
  c.n_sections(r.n_sections);
  c.objective(r.objective);
  c.revision(r.revision);
  c.updated_unix_ns(r.updated_unix_ns);
  return c;
}

std::string validate(const fleet::SectionProfile& s) {
  if (s.section_id().empty()) return "section_id: empty";
  if (s.direction() != "fwd" && s.direction() != "rev") return "direction: '" + s.direction() + "' (expected fwd or rev)";
  if (!std::isfinite(s.start_m()) || !std::isfinite(s.end_m())) return "start_m/end_m: not finite";
  if (s.end_m() < s.start_m()) return "end_m: less than start_m";
  if (!s.elevations_m().empty() && !(s.spacing_m() > 0 && std::isfinite(s.spacing_m())))
    return "spacing_m: must be > 0 with elevations";
  if (!all_finite(s.elevations_m())) return "elevations_m: not finite";
  if (!s.pass_spread_m().empty() && s.pass_spread_m().size() != s.elevations_m().size())
    return "pass_spread_m: length differs from elevations_m";
  if (!all_finite(s.pass_spread_m())) return "pass_spread_m: not finite";
  if (!std::isfinite(s.iri_m_per_km())) return "iri_m_per_km: not finite";
  if (!std::isfinite(s.pass_spread_rms_m())) return "pass_spread_rms_m: not finite";
  // The interval is NaN when unknown (both 0: not filled in); when known it holds the IRI.
  const double lo = s.iri_low_m_per_km(), hi = s.iri_high_m_per_km();
  if (lo == 0.0 && hi == 0.0) return {};
  if (std::isinf(lo) || std::isinf(hi) || (std::isfinite(lo) != std::isfinite(hi)) ||
      (std::isfinite(lo) && !(lo <= s.iri_m_per_km() && s.iri_m_per_km() <= hi)))
    return "iri_low_m_per_km/iri_high_m_per_km: expected low <= iri_m_per_km <= high, or both NaN (unknown)";
  return {};
}

std::string validate(const fleet::VehicleCalibration& c) {
  if (c.vehicle_id().empty()) return "vehicle_id: empty";
  if (c.parameter_names().size() != c.parameters().size()) return "parameters: length differs from parameter_names";
  if (!all_finite(c.parameters())) return "parameters: not finite";
  return {};
}

}  // namespace roadfleet::services
