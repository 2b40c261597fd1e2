#include "roadfleet/fleet_web/web_exports.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <vector>

#include "roadfleet/export/export_files.h"
#include "roadfleet/export/from_store.h"
#include "roadfleet/export/profile_export_files.h"
#include "roadfleet/export/profile_points.h"
#include "roadfleet/export/profile_run.h"

namespace roadfleet::fleet_web {
using nlohmann::json;

namespace {

constexpr const char* kCsv = "text/csv; charset=utf-8";
constexpr const char* kErd = "text/plain; charset=utf-8";  // ERD text form (erd.h)

IriReportInterval interval_of(std::string_view name) {
  if (name.empty())
    throw DownloadError(400, "parameter 'interval' missing (expected one of " + iri_report_interval_names() + ")");
  const auto i = find_iri_report_interval(name);
  if (!i)
    throw DownloadError(400, "parameter 'interval': expected one of " + iri_report_interval_names() + ", got '" +
                                 std::string(name.substr(0, 64)) + "'");
  return *i;
}

void require_lane(const std::string& road_id, const std::string& direction) {
  if (road_id.empty()) throw DownloadError(400, "parameter 'road' missing (expected e.g. road=R1)");
  if (direction != "fwd" && direction != "rev")
    throw DownloadError(400, "parameter 'direction': expected fwd or rev, got '" + direction.substr(0, 64) + "'");
}

/// The sections of the road (empty: every road) and direction (empty: both) as exports.
std::vector<SectionExport> exports_of(std::span<const SectionProfileRecord> sections, const std::string& road_id,
                                      const std::string& direction) {
  std::vector<SectionExport> v;
  for (const auto& r : sections)
    if ((road_id.empty() || r.road_id == road_id) && (direction.empty() || r.direction == direction))
      v.push_back(to_section_export(r));
  return v;
}

std::vector<ProfileRun> lane_runs(std::span<const SectionProfileRecord> sections, const std::string& road_id,
                                  const std::string& direction) {
  auto runs = road_profile_runs(exports_of(sections, road_id, direction));
  if (runs.empty()) throw DownloadError(404, "road " + road_id + " " + direction + ": no section with a profile");
  return runs;
}

ProfileRun section_run_of(const SectionProfileRecord& r) {
  if (r.elevations_m.size() < 2)
    throw DownloadError(404, "section '" + r.section_id + "' has no profile samples to export");
  return section_run(to_section_export(r));
}

/// Percent-encoding of a query value (RFC 3986 unreserved characters kept).
std::string query_value(std::string_view s) {
  std::string o;
  for (unsigned char c : s) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
      o += static_cast<char>(c);
    } else {
      char b[4];
      std::snprintf(b, sizeof b, "%%%02X", c);
      o += b;
    }
  }
  return o;
}

}  // namespace

Download section_erd(const SectionProfileRecord& r) {
  section_run_of(r);  // 404 unless it has a profile
  ExportFile f = section_erd_file(to_section_export(r));
  return {f.file_name(), kErd, std::move(f.content)};
}

Download section_iri_csv(const SectionProfileRecord& r, std::string_view interval) {
  const IriReportInterval i = interval_of(interval);
  const std::vector<ProfileRun> runs{section_run_of(r)};
  return {section_file_stem(r.section_id) + "_iri_" + std::string(i.name) + ".csv", kCsv,
          iri_report_file(runs, i).content};
}

Download section_points_csv(const RoadNetwork* net, const SectionProfileRecord& r) {
  const Road* road = net ? net->find(r.road_id) : nullptr;
  if (!road) throw DownloadError(404, "section '" + r.section_id + "': road " + r.road_id + " is not in the road network");
  const std::vector<ProfileRun> runs{section_run_of(r)};
  return {section_file_stem(r.section_id) + "_points.csv", kCsv, profile_points_csv(*road, runs)};
}

Download road_erd(std::span<const SectionProfileRecord> sections, const std::string& road_id,
                  const std::string& direction, std::optional<int> part) {
  require_lane(road_id, direction);
  std::vector<ExportFile> files = road_erd_files(lane_runs(sections, road_id, direction));
  const int n = static_cast<int>(files.size());
  if (!part && n > 1)
    throw DownloadError(400, "road " + road_id + " " + direction + " has " + std::to_string(n) +
                                 " runs (gaps between its sections): parameter 'part' missing (expected 1.." +
                                 std::to_string(n) + ")");
  const int k = part.value_or(1);
  if (k < 1 || k > n)
    throw DownloadError(400, "parameter 'part': expected 1.." + std::to_string(n) + ", got " + std::to_string(k));
  ExportFile& f = files[static_cast<std::size_t>(k - 1)];
  return {f.file_name(), kErd, std::move(f.content)};
}

Download road_iri_csv(std::span<const SectionProfileRecord> sections, const std::string& road_id,
                      const std::string& direction, std::string_view interval) {
  const IriReportInterval i = interval_of(interval);
  if (!direction.empty() && direction != "fwd" && direction != "rev")
    throw DownloadError(400, "parameter 'direction': expected fwd or rev, got '" + direction.substr(0, 64) + "'");
  ExportFile f = iri_report_file(road_profile_runs(exports_of(sections, road_id, direction)), i);
  std::string prefix = road_id.empty() ? "" : road_id + "_";
  if (!road_id.empty() && !direction.empty()) prefix = road_file_stem(road_id, direction) + "_";
  return {prefix + f.file_name(), kCsv, std::move(f.content)};
}

Download road_points_csv(const RoadNetwork* net, std::span<const SectionProfileRecord> sections,
                         const std::string& road_id, const std::string& direction) {
  require_lane(road_id, direction);
  if (!net || !net->find(road_id)) throw DownloadError(404, "road " + road_id + " is not in the road network");
  std::vector<ExportFile> files = profile_points_files(*net, lane_runs(sections, road_id, direction));
  ExportFile& f = files.front();  // one lane: one file
  return {f.file_name(), kCsv, std::move(f.content)};
}

json section_downloads_json(std::span<const SectionProfileRecord> sections, const SectionProfileRecord& r,
                            const RoadNetwork* net) {
  json out{{"section", json::array()}, {"lane", json::array()}};
  if (r.elevations_m.size() < 2) return out;
  const std::string id = "id=" + query_value(r.section_id);
  const std::string lane = "road=" + query_value(r.road_id) + "&direction=" + query_value(r.direction);
  const bool on_map = net && net->find(r.road_id);
  const auto add = [&](const char* group, const char* kind, std::string label, std::string href, std::string name) {
    out[group].push_back({{"kind", kind}, {"label", std::move(label)}, {"href", std::move(href)}, {"file_name", name}});
  };
  const std::string stem = section_file_stem(r.section_id);
  add("section", "erd", "ERD", "api/section/profile.erd?" + id, stem + ".erd");
  for (const auto& i : kIriReportIntervals)
    add("section", "iri", "IRI " + std::string(i.name), "api/section/iri.csv?" + id + "&interval=" + std::string(i.name),
        stem + "_iri_" + std::string(i.name) + ".csv");
  if (on_map) add("section", "points", "points (lat/lon)", "api/section/points.csv?" + id, stem + "_points.csv");

  // The lane's run that holds the section.
  const auto runs = road_profile_runs(exports_of(sections, r.road_id, r.direction));
  const auto files = road_erd_files(runs);
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& ids = runs[k].section_ids;
    if (std::find(ids.begin(), ids.end(), r.section_id) == ids.end()) continue;
    std::string href = "api/road/profile.erd?" + lane;
    if (runs.size() > 1) href += "&part=" + std::to_string(k + 1);
    add("lane", "erd", "ERD (" + std::to_string(ids.size()) + " sections joined)", href, files[k].file_name());
  }
  const std::string lane_stem = road_file_stem(r.road_id, r.direction);
  for (const auto& i : kIriReportIntervals)
    add("lane", "iri", "IRI " + std::string(i.name), "api/road/iri.csv?" + lane + "&interval=" + std::string(i.name),
        lane_stem + "_iri_" + std::string(i.name) + ".csv");
  if (on_map) add("lane", "points", "points (lat/lon)", "api/road/points.csv?" + lane, lane_stem + ".csv");
  return out;
}

}  // namespace roadfleet::fleet_web
