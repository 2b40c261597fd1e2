#pragma once
// What `fleetctl solve` and `fleetctl export` write, as plain values: one SectionExport per
// section and one VehicleExport per vehicle, whatever they were built from (a pipeline
// SectionResult, pipeline/solve_outputs.h; a profile-store record, export/from_store.h).
// The writer (export_files.h) turns them into the files of docs/formats.md "Offline solve".
//
// A field a source does not have stays at its "absent" value (NaN, empty, nullopt) and
// is written as an empty cell (CSV) or null (GeoJSON), so both sources give files of the
// same columns and keys.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace roadfleet {

struct SectionExport {
  std::string section_id;  ///< `<road_id>/<fwd|rev>/<index>`
  std::string road_id;
  std::string direction;  ///< "fwd" or "rev"
  /// The stretch reported: the profile's (and IRI's) extent, the section's own bounds
  /// unless clipped at a road end; the section's bounds when there is no profile.
  double start_m = 0.0;
  double end_m = 0.0;
  std::size_t n_passes = 0;
  std::size_t n_vehicles = 0;
  std::vector<std::string> vehicle_ids;
  double iri_m_per_km = std::numeric_limits<double>::quiet_NaN();  ///< NaN: no profile
  /// The IRI's 90 % interval (pipeline/iri_interval.h); NaN: unknown.
  double iri_low_m_per_km = std::numeric_limits<double>::quiet_NaN();
  double iri_high_m_per_km = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::string> flags;  ///< e.g. few_vehicles, wide_interval (pipeline/section_result.h)
  std::string iso8608_class;  ///< "A".."H"; empty: not classified
  /// Pipeline status (to_string(SectionStatus) of pipeline/section_result.h); empty where the source does
  /// not record it (the store keeps published profiles only, not how they were solved).
  std::string status;

  /// Consensus profile, chainage increasing along the road (both directions); empty: none.
  std::vector<double> chainage_m, elevation_m;
  /// Per-point standard deviation of the aligned passes about the consensus; empty or as
  /// long as elevation_m.
  std::vector<double> spread_m;
  /// Each pass's aligned profile on the same grid (plot only; the store does not keep them).
  std::vector<std::vector<double>> pass_profiles_m;
  /// RMS of spread_m over its finite points (spread_rms_m()); NaN: unknown.
  double pass_spread_rms_m = std::numeric_limits<double>::quiet_NaN();

  // Provenance of an offline solve (NaN / empty from the store).
  double gd_n0_m3 = std::numeric_limits<double>::quiet_NaN();  ///< ISO 8608 Gd(n0), m^3
  double objective = std::numeric_limits<double>::quiet_NaN();  ///< consensus J
  double solve_seconds = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> alignment_offsets_m;  ///< per pass segment, as applied
  /// Why a section has no profile, or what else the pipeline noted (SectionResult::message);
  /// empty from the store, which keeps published profiles only.
  std::string message;

  // Provenance of a stored profile (nullopt from an offline solve).
  std::optional<std::uint32_t> revision;
  std::optional<std::int64_t> updated_unix_ns;

  bool has_profile() const { return !elevation_m.empty(); }
};

struct VehicleExport {
  std::string vehicle_id;
  std::string model;  ///< "half_car" or "sprung_mass"
  /// Calibrated parameters by name (vehicle YAML names, e.g. Ks1_N_per_m, m_kg), same length.
  std::vector<std::string> parameter_names;
  std::vector<double> parameters;
  std::size_t n_sections = 0;  ///< sections whose consensus contributed
  double objective = std::numeric_limits<double>::quiet_NaN();
  std::optional<bool> known;  ///< given by the operator (offline solve only)
  std::optional<std::uint32_t> revision;
  std::optional<std::int64_t> updated_unix_ns;
};

/// sqrt(mean(s^2)) over the finite values of spread_m; 0 if there are none (the value
/// fleet::SectionProfile.pass_spread_rms_m carries).
double spread_rms_m(std::span<const double> spread_m);

}  // namespace roadfleet
