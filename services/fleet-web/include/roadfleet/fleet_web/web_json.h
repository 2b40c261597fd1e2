#pragma once
// What fleet-web's endpoints return, built from FleetView's records (no HTTP here, so it
// is testable on its own). CSV and the section GeoJSON are libs/export's writers (the
// same columns and keys as `fleetctl export`); JSON carries the same names as
// `fleetctl ... --json` plus iri_band (index into the IRI bands, -1: no IRI).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "roadfleet/fleet_web/fleet_view.h"
#include "roadfleet/geo/road_network.h"
#include "roadfleet/store/profile_store.h"

namespace roadfleet::fleet_web {

/// IRI bands the map colours sections by: band k holds limits[k-1] <= IRI < limits[k].
struct IriBands {
  std::vector<double> limits_m_per_km;  ///< increasing; limits.size() + 1 bands
  std::vector<std::string> colours;     ///< one per band (CSS colour)
  std::vector<std::string> labels;      ///< one per band (legend)

  /// 1.5 and 2.7 m/km are FHWA's "good" and "acceptable" limits (95 and 170 in/mi,
  /// FHWA-PL-99-017); 4 and 6 m/km split the rest as in the World Bank's paved-road
  /// condition bands (good < 2, fair 2-4, poor 4-6, bad > 6; Sayers 1986).
  static IriBands defaults();
  /// Index of the band of `iri_m_per_km`; -1 if it is not finite.
  int band_of(double iri_m_per_km) const;
  /// Empty if usable, else what is wrong (limits not increasing / not finite, counts differ).
  std::string check() const;
};

/// Section filters of the list endpoints (?road=R1&iri_min=2&iri_max=4&direction=fwd).
struct SectionFilter {
  std::string road_id;    ///< empty: every road
  std::string direction;  ///< empty, "fwd" or "rev"
  std::optional<double> iri_min_m_per_km, iri_max_m_per_km;  ///< inclusive
  bool accepts(const SectionProfileRecord& r) const;
};

/// The IRI interval of a section, when the profile carries one (nullopt: not published).
std::optional<std::pair<double, double>> iri_interval_m_per_km(const SectionProfileRecord& r);

nlohmann::json bands_json(const IriBands& bands);
/// One section; with_samples adds chainage_m, elevations_m and pass_spread_m.
nlohmann::json section_json(const SectionProfileRecord& r, const IriBands& bands, bool with_samples);
nlohmann::json sections_json(std::span<const SectionProfileRecord> records, const IriBands& bands);
/// libs/export sections_geojson (the section's stretch of road, in direction of travel)
/// plus iri_band, pass_spread_rms_m and vehicle_ids. Sections not in the network are
/// left out and listed in the collection's "not_in_network".
nlohmann::json sections_geojson(const RoadNetwork& net, std::span<const SectionProfileRecord> records,
                                const IriBands& bands);
/// libs/export sections.csv / profile file / vehicles.csv / section plot (SVG).
std::string sections_csv(std::span<const SectionProfileRecord> records);
std::string profile_csv(const SectionProfileRecord& r);
std::string section_plot_svg(const SectionProfileRecord& r);
std::string vehicles_csv(std::span<const VehicleCalibrationRecord> records);

nlohmann::json revision_json(const SectionRevision& r);
nlohmann::json vehicles_json(std::span<const VehicleCalibrationRecord> records);
/// age_s = now - the service's own time stamp.
nlohmann::json services_json(std::span<const ServiceHealth> services, std::int64_t now_unix_ns);

}  // namespace roadfleet::fleet_web
