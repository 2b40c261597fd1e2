#include "roadfleet/export/export_files.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <stdexcept>

#include "roadfleet/export/iri_report.h"
#include "roadfleet/export/profile_export_files.h"
#include "roadfleet/export/profile_run.h"
#include "roadfleet/export/section_plot.h"
#include "roadfleet/vehicle/vehicle_parameters.h"

namespace roadfleet {

std::string section_file_stem(std::string_view section_id) {
  std::string s(section_id);
  for (char& c : s)
    if (c == '/' || c == '\\') c = '_';
  return s;
}

std::string road_file_stem(std::string_view road_id, std::string_view direction) {
  return section_file_stem(std::string(road_id) + "/" + std::string(direction));
}

namespace {

/// printf %.<precision>g; empty for NaN / infinity.
std::string num(double v, int precision) {
  if (!std::isfinite(v)) return "";
  char b[40];
  std::snprintf(b, sizeof b, "%.*g", precision, v);
  return b;
}

template <class T>
std::string opt(const std::optional<T>& v) {
  return v ? std::to_string(*v) : "";
}

/// RFC 4180: quoted (inner quotes doubled) only if it holds , " CR or LF.
std::string text(std::string_view s) {
  if (s.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(s);
  std::string o = "\"";
  for (char c : s) {
    if (c == '"') o += '"';
    o += c;
  }
  return o + '"';
}

template <class T, class F>
std::string joined(const std::vector<T>& v, F&& cell) {
  std::string o;
  for (const auto& x : v) o += (o.empty() ? "" : ";") + cell(x);
  return o;
}

/// Appends the cells with ',' between them and '\n' at the end.
void row(std::string& out, const std::vector<std::string>& cells) {
  bool first = true;
  for (const auto& c : cells) {
    if (!first) out += ',';
    out += c;
    first = false;
  }
  out += '\n';
}

void write_file(const std::filesystem::path& path, const std::string& content) {
  std::ofstream o(path, std::ios::binary);
  o << content;
  o.close();
  if (!o) throw std::runtime_error(path.string() + ": cannot write");
}

void write_export_file(const std::filesystem::path& out, const ExportFile& f) { write_file(out / f.path, f.content); }

std::vector<std::string> parameter_columns(std::span<const VehicleExport> vehicles) {
  std::vector<std::string> cols = vehicle_parameter_names(VehicleModel::half_car);
  for (const auto& n : vehicle_parameter_names(VehicleModel::sprung_mass)) cols.push_back(n);
  for (const auto& v : vehicles)
    for (const auto& n : v.parameter_names)
      if (std::find(cols.begin(), cols.end(), n) == cols.end()) cols.push_back(n);
  return cols;
}

}  // namespace

double spread_rms_m(std::span<const double> spread_m) {
  double ss = 0;
  std::size_t n = 0;
  for (double s : spread_m)
    if (std::isfinite(s)) ss += s * s, ++n;
  return n ? std::sqrt(ss / static_cast<double>(n)) : 0.0;
}

std::string sections_csv(std::span<const SectionExport> sections) {
  std::string o;
  row(o, {kSectionsCsvColumns.begin(), kSectionsCsvColumns.end()});
  const auto n4 = [](double v) { return num(v, 4); };
  for (const auto& s : sections)
    row(o, {text(s.section_id), text(s.road_id), text(s.direction), num(s.start_m, 10), num(s.end_m, 10),
            std::to_string(s.n_passes), std::to_string(s.n_vehicles), num(s.iri_m_per_km, 6), text(s.iso8608_class),
            text(s.status), num(s.gd_n0_m3, 6), num(s.objective, 6),
            num(s.solve_seconds, 4), joined(s.alignment_offsets_m, n4), num(s.pass_spread_rms_m, 6),
            text(joined(s.vehicle_ids, [](const std::string& id) { return id; })), opt(s.revision),
            opt(s.updated_unix_ns), num(s.iri_low_m_per_km, 6), num(s.iri_high_m_per_km, 6),
            text(joined(s.flags, [](const std::string& f) { return f; })), text(s.message)});
  return o;
}

std::string profile_csv(const SectionExport& s) {
  const std::size_t n = s.elevation_m.size();
  if (n == 0) throw std::invalid_argument("profile_csv: section " + s.section_id + " has no profile");
  if (s.chainage_m.size() != n)
    throw std::invalid_argument("profile_csv: section " + s.section_id + ": chainage_m and elevation_m differ in length");
  const bool spread = !s.spread_m.empty();
  if (spread && s.spread_m.size() != n)
    throw std::invalid_argument("profile_csv: section " + s.section_id + ": spread_m and elevation_m differ in length");
  std::string o = spread ? "chainage_m,elevation_m,spread_m\n" : "chainage_m,elevation_m\n";
  for (std::size_t i = 0; i < n; ++i) {
    o += num(s.chainage_m[i], 10) + ',' + num(s.elevation_m[i], 10);
    if (spread) o += ',' + num(s.spread_m[i], 10);
    o += '\n';
  }
  return o;
}

std::string vehicles_csv(std::span<const VehicleExport> vehicles) {
  const std::vector<std::string> cols = parameter_columns(vehicles);
  std::vector<std::string> header{"vehicle_id", "model"};
  header.insert(header.end(), cols.begin(), cols.end());
  header.insert(header.end(), {"m_over_k_s2", "n_sections", "objective", "known", "revision", "updated_unix_ns"});
  std::string o;
  row(o, header);
  for (const auto& v : vehicles) {
    if (v.parameter_names.size() != v.parameters.size())
      throw std::invalid_argument("vehicles_csv: vehicle " + v.vehicle_id +
                                  ": parameter_names and parameters differ in length");
    const auto value = [&](std::string_view name) {
      const auto it = std::find(v.parameter_names.begin(), v.parameter_names.end(), name);
      return it == v.parameter_names.end() ? NAN : v.parameters[static_cast<std::size_t>(it - v.parameter_names.begin())];
    };
    std::vector<std::string> cells{text(v.vehicle_id), text(v.model)};
    for (const auto& c : cols) cells.push_back(num(value(c), 10));
    cells.insert(cells.end(), {num(value("m_kg") / value("k_N_per_m"), 10), std::to_string(v.n_sections),
                               num(v.objective, 6), v.known ? (*v.known ? "true" : "false") : "", opt(v.revision),
                               opt(v.updated_unix_ns)});
    row(o, cells);
  }
  return o;
}

nlohmann::json sections_geojson(const RoadNetwork& net, std::span<const SectionExport> sections,
                                std::vector<std::string>* not_in_network) {
  std::map<std::string, Section, std::less<>> by_id;
  for (auto& s : net.all_sections()) by_id.emplace(s.section_id, s);
  const auto or_null = [](bool present, const auto& v) { return present ? nlohmann::json(v) : nlohmann::json(); };
  std::vector<SectionFeature> features;
  for (const auto& s : sections) {
    const auto it = by_id.find(s.section_id);
    if (it == by_id.end()) {
      if (not_in_network) not_in_network->push_back(s.section_id);
      continue;
    }
    features.push_back({it->second, nlohmann::json{
                                        {"iri_m_per_km", or_null(std::isfinite(s.iri_m_per_km), s.iri_m_per_km)},
                                        {"iri_low_m_per_km", or_null(std::isfinite(s.iri_low_m_per_km), s.iri_low_m_per_km)},
                                        {"iri_high_m_per_km", or_null(std::isfinite(s.iri_high_m_per_km), s.iri_high_m_per_km)},
                                        {"iso8608_class", or_null(!s.iso8608_class.empty(), s.iso8608_class)},
                                        {"n_passes", s.n_passes},
                                        {"n_vehicles", s.n_vehicles},
                                        {"status", or_null(!s.status.empty(), s.status)},
                                        {"revision", or_null(s.revision.has_value(), s.revision.value_or(0))},
                                        {"message", or_null(!s.message.empty(), s.message)},
                                    }});
  }
  return sections_to_geojson(net, features);
}

ExportSummary write_export(const std::filesystem::path& out, std::span<const SectionExport> sections,
                           std::span<const VehicleExport> vehicles, const RoadNetwork* net) {
  namespace fs = std::filesystem;
  fs::create_directories(out / "profiles");
  fs::create_directories(out / "plots");
  fs::create_directories(out / "erd" / "sections");
  fs::create_directories(out / "erd" / "roads");
  fs::create_directories(out / "iri");
  ExportSummary summary;
  write_file(out / "sections.csv", sections_csv(sections));
  summary.sections = sections.size();
  for (const auto& s : sections) {
    if (!s.has_profile()) continue;
    const std::string stem = section_file_stem(s.section_id);
    write_file(out / "profiles" / (stem + ".csv"), profile_csv(s));
    write_file(out / "plots" / (stem + ".svg"), section_plot_svg(s));
    ++summary.profiles;
    if (s.elevation_m.size() >= 2) {
      write_export_file(out, section_erd_file(s));
      ++summary.erd_sections;
    }
  }
  const std::vector<ProfileRun> runs = road_profile_runs(sections);
  for (const auto& f : road_erd_files(runs)) {
    write_export_file(out, f);
    ++summary.erd_roads;
  }
  for (const auto& interval : kIriReportIntervals) {
    write_export_file(out, iri_report_file(runs, interval));
    for (const auto& r : runs) summary.iri_intervals += iri_intervals(r, interval.length_m).size();
  }
  write_file(out / "vehicles.csv", vehicles_csv(vehicles));
  summary.vehicles = vehicles.size();
  if (net) {
    const nlohmann::json geo = sections_geojson(*net, sections, &summary.not_in_network);
    summary.geojson_features = geo["features"].size();
    write_file(out / "sections.geojson", geo.dump(1) + "\n");
    const auto points = profile_points_files(*net, runs);
    if (!points.empty()) fs::create_directories(out / "points");
    for (const auto& f : points) {
      write_export_file(out, f);
      ++summary.point_files;
    }
  }
  return summary;
}

}  // namespace roadfleet
