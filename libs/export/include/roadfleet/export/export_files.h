#pragma once
// The files of `fleetctl solve` and `fleetctl export` (docs/formats.md "Offline solve"); one
// writer for both, from SectionExport / VehicleExport (section_export.h):
//
//   OUT/sections.csv   one row per section, kSectionsCsvColumns:
//       section_id,road_id,direction,start_m,end_m,n_passes,n_vehicles,iri_m_per_km,
//       iso8608_class (the contract), then status,gd_n0_m3,objective,
//       solve_seconds,alignment_offsets_m,pass_spread_rms_m,vehicle_ids,revision,
//       updated_unix_ns,iri_low_m_per_km,iri_high_m_per_km,flags,message. Lists
//       (alignment_offsets_m, vehicle_ids, flags) are ';'-separated; pass_spread_rms_m is
//       the RMS of the passes' spread about the consensus (a spread, not an uncertainty);
//       iri_low/high_m_per_km the IRI's 90 % interval (its uncertainty); message why a
//       section has no profile (an offline solve's; empty from the store).
//   OUT/profiles/<section_file_stem>.csv   chainage_m,elevation_m[,spread_m] for each
//       section with a profile (spread_m when the section has one).
//   OUT/plots/<section_file_stem>.svg      section_plot_svg (section_plot.h), same sections.
//   OUT/vehicles.csv   vehicle_id,model, the parameter columns (kHalfCarParameterNames,
//       m_kg, k_N_per_m, then any other parameter name in order of first appearance),
//       m_over_k_s2 (sprung mass: the ratio the consensus identifies),
//       n_sections,objective,known,revision,updated_unix_ns.
//   OUT/sections.geojson (given a road network)   each section as a LineString
//       (geo sections_to_geojson) with iri_m_per_km, iso8608_class, n_passes,
//       n_vehicles, status, revision, message.
//   OUT/erd/sections/<section_file_stem>.erd   each section's profile as an ERD file (erd.h).
//   OUT/erd/roads/<road_file_stem>.erd   each road lane's sections joined by chainage
//       (profile_run.h: datums matched, a run per stretch without gaps); a lane with gaps
//       has several runs, <road_file_stem>_part<k>.erd, k = 1, 2, ... in chainage order.
//   OUT/iri/iri_<10m|100m|0.1mi>.csv   IRI of the joined runs per report interval, in m/km
//       and in/mi (iri_report.h).
//   OUT/points/<road_file_stem>.csv (given a road network)   every profile sample of the
//       joined runs with its lat/lon on the road (profile_points.h).
//   The erd/, iri/ and points/ files are named and written by profile_export_files.h, which
//   fleet-web's download endpoints use too (the same bytes under the same names).
//
// Absent values (NaN, empty, nullopt; see section_export.h) are empty cells in CSV and
// null in GeoJSON: every column and key is there whatever the source. Numbers are
// printf %.10g (chainage, elevations, parameters), %.6g (IRI and other measures),
// %.4g (offsets, seconds); text cells are quoted (RFC 4180) only if they hold a comma,
// a double quote or a line break.
#include <array>
#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "roadfleet/export/section_export.h"
#include "roadfleet/geo/road_network.h"

namespace roadfleet {

/// File stem of a section's profile and plot: `R1/fwd/3` -> `R1_fwd_3` (`/` and `\` -> `_`).
std::string section_file_stem(std::string_view section_id);
/// File stem of a road lane's files: ("R1", "fwd") -> `R1_fwd`.
std::string road_file_stem(std::string_view road_id, std::string_view direction);

inline constexpr std::array<std::string_view, 22> kSectionsCsvColumns{
    "section_id",  "road_id",         "direction",   "start_m",       "end_m",
    "n_passes",    "n_vehicles",      "iri_m_per_km", "iso8608_class", "status",
    "gd_n0_m3",    "objective",       "solve_seconds", "alignment_offsets_m",
    "pass_spread_rms_m", "vehicle_ids", "revision",  "updated_unix_ns",
    "iri_low_m_per_km", "iri_high_m_per_km", "flags", "message"};

/// sections.csv, header and one row per section, in the given order.
std::string sections_csv(std::span<const SectionExport> sections);

/// A section's profile file. Throws std::invalid_argument naming the section if it has no
/// profile or chainage_m / spread_m are not as long as elevation_m.
std::string profile_csv(const SectionExport& section);

/// vehicles.csv, header and one row per vehicle. Throws std::invalid_argument naming the
/// vehicle if parameter_names and parameters differ in length.
std::string vehicles_csv(std::span<const VehicleExport> vehicles);

/// sections.geojson of the sections found in `net` (by section_id); the ids of the others
/// are appended to *not_in_network (if given).
nlohmann::json sections_geojson(const RoadNetwork& net, std::span<const SectionExport> sections,
                                std::vector<std::string>* not_in_network = nullptr);

struct ExportSummary {
  std::size_t sections = 0;          ///< rows of sections.csv
  std::size_t profiles = 0;          ///< profile files (= plots)
  std::size_t vehicles = 0;          ///< rows of vehicles.csv
  std::size_t geojson_features = 0;  ///< 0 without a road network
  std::vector<std::string> not_in_network;  ///< sections left out of sections.geojson
  std::size_t erd_sections = 0;      ///< files in erd/sections
  std::size_t erd_roads = 0;         ///< files in erd/roads (joined runs)
  std::size_t iri_intervals = 0;     ///< rows of the three iri/ files together
  std::size_t point_files = 0;       ///< files in points/ (0 without a road network)
};

/// Writes every file above into `out` (created with profiles/, plots/, erd/, iri/ and
/// points/; existing files are replaced). No sections.geojson if `net` is null. Throws std::runtime_error naming
/// the file if one cannot be written.
ExportSummary write_export(const std::filesystem::path& out, std::span<const SectionExport> sections,
                           std::span<const VehicleExport> vehicles, const RoadNetwork* net);

}  // namespace roadfleet
