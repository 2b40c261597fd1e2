#include "roadfleet/fleet_web/web_json.h"

#include <cmath>
#include <map>
#include <sstream>

#include "roadfleet/export/export_files.h"
#include "roadfleet/export/from_store.h"
#include "roadfleet/export/section_plot.h"

namespace roadfleet::fleet_web {
using nlohmann::json;

IriBands IriBands::defaults() {
  return {{1.5, 2.7, 4.0, 6.0},
          {"#1a9850", "#91cf60", "#fee08b", "#fc8d59", "#d73027"},
          {"good", "acceptable", "fair", "poor", "bad"}};
}

int IriBands::band_of(double iri) const {
  if (!std::isfinite(iri)) return -1;
  int k = 0;
  while (k < static_cast<int>(limits_m_per_km.size()) && iri >= limits_m_per_km[k]) ++k;
  return k;
}

std::string IriBands::check() const {
  for (std::size_t i = 0; i < limits_m_per_km.size(); ++i) {
    if (!std::isfinite(limits_m_per_km[i]) || limits_m_per_km[i] < 0)
      return "limit " + std::to_string(i) + " must be a finite number >= 0";
    if (i > 0 && !(limits_m_per_km[i] > limits_m_per_km[i - 1])) return "limits must be increasing";
  }
  if (colours.size() != limits_m_per_km.size() + 1)
    return "expected " + std::to_string(limits_m_per_km.size() + 1) + " colours (one more than limits), got " +
           std::to_string(colours.size());
  if (labels.size() != colours.size())
    return "expected " + std::to_string(colours.size()) + " labels (one per colour), got " +
           std::to_string(labels.size());
  return {};
}

bool SectionFilter::accepts(const SectionProfileRecord& r) const {
  if (!road_id.empty() && r.road_id != road_id) return false;
  if (!direction.empty() && r.direction != direction) return false;
  if (iri_min_m_per_km && !(r.iri_m_per_km >= *iri_min_m_per_km)) return false;
  if (iri_max_m_per_km && !(r.iri_m_per_km <= *iri_max_m_per_km)) return false;
  return true;
}

std::optional<std::pair<double, double>> iri_interval_m_per_km(const SectionProfileRecord& r) {
  // The 90 % interval of the IRI (pipeline/iri_interval.h); NaN: not known for this revision.
  if (!std::isfinite(r.iri_low_m_per_km) || !std::isfinite(r.iri_high_m_per_km)) return std::nullopt;
  return std::pair{r.iri_low_m_per_km, r.iri_high_m_per_km};
}

json bands_json(const IriBands& b) {
  json arr = json::array();
  for (std::size_t k = 0; k < b.colours.size(); ++k) {
    json lo = k == 0 ? json(0.0) : json(b.limits_m_per_km[k - 1]);
    json hi = k < b.limits_m_per_km.size() ? json(b.limits_m_per_km[k]) : json();
    arr.push_back({{"band", k}, {"label", b.labels[k]}, {"colour", b.colours[k]}, {"min_m_per_km", lo},
                   {"max_m_per_km", hi}});
  }
  return arr;
}

namespace {
json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(); }
}  // namespace

json section_json(const SectionProfileRecord& r, const IriBands& bands, bool with_samples) {
  const bool has_profile = !r.elevations_m.empty();
  json j{{"section_id", r.section_id},
         {"road_id", r.road_id},
         {"direction", r.direction},
         {"start_m", r.start_m},
         {"end_m", r.end_m},
         {"spacing_m", r.spacing_m},
         {"n_samples", r.elevations_m.size()},
         {"pass_spread_rms_m", r.pass_spread_rms_m},
         {"iri_m_per_km", has_profile ? finite_or_null(r.iri_m_per_km) : json()},
         {"iri_band", has_profile ? bands.band_of(r.iri_m_per_km) : -1},
         {"iso8608_class", r.iso8608_class},
         {"n_vehicles", r.n_vehicles},
         {"n_passes", r.n_passes},
         {"vehicle_ids", r.vehicle_ids},
         {"revision", r.revision},
         {"updated_unix_ns", r.updated_unix_ns}};
  const auto interval = iri_interval_m_per_km(r);
  j["iri_interval_m_per_km"] = interval ? json::array({interval->first, interval->second}) : json();
  if (with_samples) {
    std::vector<double> x(r.elevations_m.size());
    for (std::size_t k = 0; k < x.size(); ++k) x[k] = r.start_m + r.spacing_m * static_cast<double>(k);
    j["chainage_m"] = x;
    j["elevations_m"] = r.elevations_m;
    j["pass_spread_m"] = r.pass_spread_m;
  }
  return j;
}

json sections_json(std::span<const SectionProfileRecord> records, const IriBands& bands) {
  json arr = json::array();
  for (const auto& r : records) arr.push_back(section_json(r, bands, false));
  return arr;
}

namespace {
std::vector<SectionExport> exports_of(std::span<const SectionProfileRecord> records) {
  std::vector<SectionExport> v;
  v.reserve(records.size());
  for (const auto& r : records) v.push_back(to_section_export(r));
  return v;
}
}  // namespace

json sections_geojson(const RoadNetwork& net, std::span<const SectionProfileRecord> records, const IriBands& bands) {
  std::vector<std::string> missing;
  json fc = roadfleet::sections_geojson(net, exports_of(records), &missing);
  std::map<std::string, const SectionProfileRecord*> by_id;
  for (const auto& r : records) by_id[r.section_id] = &r;
  for (auto& f : fc["features"]) {
    auto& p = f["properties"];
    const SectionProfileRecord& r = *by_id.at(p["section_id"].get<std::string>());
    p["iri_band"] = r.elevations_m.empty() ? -1 : bands.band_of(r.iri_m_per_km);
    p["pass_spread_rms_m"] = r.pass_spread_rms_m;
    p["vehicle_ids"] = r.vehicle_ids;
    // The stretch the profile covers (a road-end section may be reported on less).
    if (!r.elevations_m.empty()) {
      p["profile_start_m"] = r.start_m;
      p["profile_end_m"] = r.start_m + r.spacing_m * static_cast<double>(r.elevations_m.size() - 1);
    }
  }
  fc["not_in_network"] = missing;
  return fc;
}

std::string sections_csv(std::span<const SectionProfileRecord> records) {
  return roadfleet::sections_csv(exports_of(records));
}

std::string profile_csv(const SectionProfileRecord& r) { return roadfleet::profile_csv(to_section_export(r)); }

std::string section_plot_svg(const SectionProfileRecord& r) {
  return roadfleet::section_plot_svg(to_section_export(r));
}

std::string vehicles_csv(std::span<const VehicleCalibrationRecord> records) {
  std::vector<VehicleExport> v;
  for (const auto& r : records) v.push_back(to_vehicle_export(r));
  return roadfleet::vehicles_csv(v);
}

json revision_json(const SectionRevision& r) {
  return {{"revision", r.revision},
          {"updated_unix_ns", r.updated_unix_ns},
          {"iri_m_per_km", finite_or_null(r.iri_m_per_km)},
          {"iri_low_m_per_km", finite_or_null(r.iri_low_m_per_km)},
          {"iri_high_m_per_km", finite_or_null(r.iri_high_m_per_km)},
          {"pass_spread_rms_m", r.pass_spread_rms_m},
          {"iso8608_class", r.iso8608_class},
          {"n_vehicles", r.n_vehicles},
          {"n_passes", r.n_passes}};
}

json vehicles_json(std::span<const VehicleCalibrationRecord> records) {
  json arr = json::array();
  for (const auto& c : records) {
    json params = json::object();
    for (std::size_t i = 0; i < c.parameter_names.size() && i < c.parameters.size(); ++i)
      params[c.parameter_names[i]] = c.parameters[i];
    arr.push_back({{"vehicle_id", c.vehicle_id},
                   {"model", c.model},
                   {"parameter_names", c.parameter_names},
                   {"parameters", params},
                   {"n_sections", c.n_sections},
                   {"objective", finite_or_null(c.objective)},
                   {"revision", c.revision},
                   {"updated_unix_ns", c.updated_unix_ns}});
  }
  return arr;
}

json services_json(std::span<const ServiceHealth> services, std::int64_t now) {
  json arr = json::array();
  for (const auto& s : services) {
    json counters = json::object();
    for (const auto& [k, v] : s.counters) counters[k] = finite_or_null(v);
    arr.push_back({{"service_id", s.service_id},
                   {"service_kind", s.service_kind},
                   {"state", s.state},
                   {"pid", s.pid},
                   {"unix_ns", s.unix_ns},
                   {"age_s", static_cast<double>(now - s.unix_ns) * 1e-9},
                   {"counters", counters}});
  }
  return arr;
}

}  // namespace roadfleet::fleet_web
