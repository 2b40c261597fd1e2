#include "roadfleet/services/section_result_convert.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace roadfleet::services {

std::string join_flags(const std::vector<std::string>& flags) {
  std::string out;
  for (const auto& f : flags) out += (out.empty() ? "" : ";") + f;
  return out;
}

std::vector<std::string> split_flags(const std::string& text) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const auto end = std::min(text.find(';', pos), text.size());
    if (end > pos) out.push_back(text.substr(pos, end - pos));
    pos = end + 1;
  }
  return out;
}

std::vector<std::string> parameter_names(VehicleModel model) {
  if (model == VehicleModel::half_car) return {kHalfCarParameterNames.begin(), kHalfCarParameterNames.end()};
  return {"m_kg", "k_N_per_m"};
}

fleet::SectionProfile to_dds(const SectionResult& r, std::uint32_t revision, std::int64_t updated_unix_ns) {
  fleet::SectionProfile s;
  s.section_id(r.section.section_id);
  s.road_id(r.section.road_id);
  s.direction(std::string(to_string(r.section.direction)));
  s.start_m(r.reported_start_m());
  s.end_m(r.reported_end_m());
  s.spacing_m(r.spacing_m);
  s.elevations_m(r.elevation_m);
  s.pass_spread_m(r.spread_m);
  double ss = 0.0;
  std::size_t n = 0;
  for (double v : r.spread_m)
    if (std::isfinite(v)) ss += v * v, ++n;
  s.pass_spread_rms_m(n ? std::sqrt(ss / static_cast<double>(n)) : 0.0);
  s.iri_m_per_km(r.iri_m_per_km);
  s.iso8608_class(to_string(r.iso_class));
  s.n_vehicles(static_cast<std::uint32_t>(r.n_vehicles));
  s.n_passes(static_cast<std::uint32_t>(r.n_passes));
  s.vehicle_ids(r.vehicle_ids);
  s.revision(revision);
  s.updated_unix_ns(updated_unix_ns);
  s.iri_low_m_per_km(r.iri_interval.low_m_per_km);
  s.iri_high_m_per_km(r.iri_interval.high_m_per_km);
  s.flags(join_flags(r.flags));
  return s;
}

fleet::VehicleCalibration to_dds(const VehicleCalibration& c, std::uint32_t revision, std::int64_t updated_unix_ns) {
  fleet::VehicleCalibration v;
  v.vehicle_id(c.vehicle_id);
  v.model(std::string(to_string(c.model)));
  v.parameter_names(parameter_names(c.model));
  std::vector<double> values;
  if (const auto* h = std::get_if<HalfCarParameters>(&c.parameters.parameters)) {
    const auto a = to_array(*h);
    values.assign(a.begin(), a.end());
  } else if (const auto* m = std::get_if<SprungMassParameters>(&c.parameters.parameters)) {
    values = {m->m_kg, m->k_N_per_m};
  }
  v.parameters(values);
  v.n_sections(static_cast<std::uint32_t>(c.n_sections));
  v.objective(c.objective);
  v.revision(revision);
  v.updated_unix_ns(updated_unix_ns);
  return v;
}

VehicleCalibration from_dds(const fleet::VehicleCalibration& v) {
  const auto model = parse_vehicle_model(v.model());
  if (!model) throw std::invalid_argument("calibration of " + v.vehicle_id() + ": unknown model '" + v.model() + "'");
  if (v.parameter_names() != parameter_names(*model))
    throw std::invalid_argument("calibration of " + v.vehicle_id() + ": parameter names do not match " + v.model());
  if (v.parameters().size() != v.parameter_names().size())
    throw std::invalid_argument("calibration of " + v.vehicle_id() + ": parameter count mismatch");
  VehicleCalibration c;
  c.vehicle_id = v.vehicle_id();
  c.model = *model;
  c.parameters.vehicle_id = v.vehicle_id();
  if (*model == VehicleModel::half_car) {
    std::array<double, kHalfCarParameterCount> a{};
    std::copy(v.parameters().begin(), v.parameters().end(), a.begin());
    c.parameters.parameters = half_car_from_array(a);
  } else {
    c.parameters.parameters = SprungMassParameters{v.parameters()[0], v.parameters()[1]};
  }
  c.n_sections = v.n_sections();
  c.objective = v.objective();
  return c;
}

}  // namespace roadfleet::services
