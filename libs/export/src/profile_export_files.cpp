#include "roadfleet/export/profile_export_files.h"

#include <map>

#include "roadfleet/export/erd.h"
#include "roadfleet/export/export_files.h"
#include "roadfleet/export/profile_points.h"

namespace roadfleet {

std::string ExportFile::file_name() const {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

ExportFile section_erd_file(const SectionExport& s) {
  const ProfileRun run = section_run(s);
  return {"erd/sections/" + section_file_stem(s.section_id) + ".erd",
          erd_text(run, erd_section_title(run, s.section_id), s.updated_unix_ns)};
}

std::vector<ExportFile> road_erd_files(std::span<const ProfileRun> runs) {
  // Runs per lane, to name a lane's files (one run: no part number).
  std::map<std::string, std::size_t> runs_per_lane, part;
  for (const auto& r : runs) ++runs_per_lane[road_file_stem(r.road_id, r.direction)];
  std::vector<ExportFile> files;
  for (const auto& r : runs) {
    const std::string lane = road_file_stem(r.road_id, r.direction);
    const std::string name = runs_per_lane[lane] == 1 ? lane : lane + "_part" + std::to_string(++part[lane]);
    files.push_back({"erd/roads/" + name + ".erd", erd_text(r, erd_road_title(r))});
  }
  return files;
}

std::optional<IriReportInterval> find_iri_report_interval(std::string_view name) {
  for (const auto& i : kIriReportIntervals)
    if (i.name == name) return i;
  return std::nullopt;
}

std::string iri_report_interval_names() {
  std::string s;
  for (const auto& i : kIriReportIntervals) s += (s.empty() ? "" : ", ") + std::string(i.name);
  return s;
}

ExportFile iri_report_file(std::span<const ProfileRun> runs, const IriReportInterval& interval) {
  return {"iri/iri_" + std::string(interval.name) + ".csv", iri_report_csv(runs, interval.length_m)};
}

std::vector<ExportFile> profile_points_files(const RoadNetwork& net, std::span<const ProfileRun> runs) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<ProfileRun>> lanes;
  for (const auto& r : runs) {
    if (!net.find(r.road_id)) continue;
    const std::string lane = road_file_stem(r.road_id, r.direction);
    if (!lanes.count(lane)) order.push_back(lane);
    lanes[lane].push_back(r);
  }
  std::vector<ExportFile> files;
  for (const auto& lane : order) {
    const auto& lane_runs = lanes[lane];
    files.push_back({"points/" + lane + ".csv", profile_points_csv(*net.find(lane_runs.front().road_id), lane_runs)});
  }
  return files;
}

}  // namespace roadfleet
