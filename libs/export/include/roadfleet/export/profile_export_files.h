#pragma once
// The profile exports (docs/formats.md "Profile exports") as named files in memory, so that
// `fleetctl solve` / `fleetctl export` (write_export, export_files.h) and fleet-web's
// download endpoints give the same bytes under the same names: one writer.
//
//   erd/sections/<section_file_stem>.erd     one section's profile (erd.h)
//   erd/roads/<road_file_stem>[_part<k>].erd  a road lane's sections joined by chainage
//       (profile_run.h); a lane with gaps has several runs, numbered k = 1, 2, ... in
//       chainage order; a lane with one run has no part number
//   iri/iri_<10m|100m|0.1mi>.csv              IRI per report interval of the runs (iri_report.h)
//   points/<road_file_stem>.csv               every sample of a lane's runs with lat/lon on the
//       road (profile_points.h), for the lanes of roads in the network
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "roadfleet/export/iri_report.h"
#include "roadfleet/export/profile_run.h"
#include "roadfleet/export/section_export.h"
#include "roadfleet/geo/road_network.h"

namespace roadfleet {

/// A file of an export: its path relative to the export directory ('/'-separated) and content.
struct ExportFile {
  std::string path;
  std::string content;
  /// The last path component (e.g. `R1_fwd_3.erd`).
  std::string file_name() const;
};

/// erd/sections/<stem>.erd, titled erd_section_title, DATE from updated_unix_ns. Throws
/// std::invalid_argument naming the section if it has fewer than 2 profile samples.
ExportFile section_erd_file(const SectionExport& section);

/// erd/roads/... of every run, in the order given (road_profile_runs' order: runs of one
/// lane in chainage order); parts are numbered per lane.
std::vector<ExportFile> road_erd_files(std::span<const ProfileRun> runs);

/// The report interval named `name` ("10m", "100m", "0.1mi"); nullopt if none is.
std::optional<IriReportInterval> find_iri_report_interval(std::string_view name);
/// "10m, 100m, 0.1mi": the names, for messages.
std::string iri_report_interval_names();

/// iri/iri_<name>.csv of the runs.
ExportFile iri_report_file(std::span<const ProfileRun> runs, const IriReportInterval& interval);

/// points/<lane>.csv of every lane whose road is in `net` (runs of other roads are left out),
/// in the order of the lanes' first runs.
std::vector<ExportFile> profile_points_files(const RoadNetwork& net, std::span<const ProfileRun> runs);

}  // namespace roadfleet
