#include "roadfleet/pipeline/solve_outputs.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "roadfleet/pipeline/svg_plot.h"

namespace roadfleet {

std::string section_file_stem(std::string_view section_id) {
  std::string s(section_id);
  for (char& c : s)
    if (c == '/' || c == '\\') c = '_';
  return s;
}

namespace {

std::string g(double v, int precision = 10) {
  if (!std::isfinite(v)) return "";
  char b[40];
  std::snprintf(b, sizeof b, "%.*g", precision, v);
  return b;
}

std::ofstream open_out(const std::filesystem::path& p) {
  std::ofstream o(p);
  if (!o) throw std::runtime_error(p.string() + ": cannot write");
  return o;
}

double mean_finite(const std::vector<double>& v) {
  double s = 0;
  std::size_t n = 0;
  for (double x : v)
    if (std::isfinite(x)) {
      s += x;
      ++n;
    }
  return n ? s / static_cast<double>(n) : NAN;
}

}  // namespace

std::string section_plot_svg(const SectionResult& r) {
  SvgPlot plot;
  char title[200];
  std::snprintf(title, sizeof title, "%s  IRI %.2f m/km  class %s  %zu passes, %zu vehicles (%s)",
                r.section.section_id.c_str(), r.iri_m_per_km, to_string(r.iso_class).c_str(), r.n_passes,
                r.n_vehicles, r.status.c_str());
  plot.title = title;
  plot.x_label = "chainage (m)";
  plot.y_label = "elevation (mm)";
  const auto mm = [](const std::vector<double>& v) {
    std::vector<double> o(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) o[i] = 1000 * v[i];
    return o;
  };
  if (!r.spread_m.empty()) {
    SvgBand b;
    b.x = r.chainage_m;
    for (std::size_t i = 0; i < r.elevation_m.size(); ++i) {
      b.lower.push_back(1000 * (r.elevation_m[i] - r.spread_m[i]));
      b.upper.push_back(1000 * (r.elevation_m[i] + r.spread_m[i]));
    }
    b.colour = "#d62728";
    b.opacity = 0.2;
    b.label = "consensus +- spread";
    plot.bands.push_back(std::move(b));
  }
  for (std::size_t p = 0; p < r.pass_profiles_m.size(); ++p) {
    SvgSeries s;
    s.x = r.chainage_m;
    s.y = mm(r.pass_profiles_m[p]);
    s.colour = "#7f7f7f";
    s.opacity = 0.45;
    s.width_px = 0.7;
    if (p == 0) s.label = "passes (aligned)";
    plot.series.push_back(std::move(s));
  }
  SvgSeries c;
  c.x = r.chainage_m;
  c.y = mm(r.elevation_m);
  c.colour = "#d62728";
  c.width_px = 1.6;
  c.label = "consensus";
  plot.series.push_back(std::move(c));
  return render_svg(plot);
}

void write_solve_outputs(const std::filesystem::path& out, const RoadNetwork& net, const SolveReport& report,
                         const CalibrationBook& book) {
  namespace fs = std::filesystem;
  fs::create_directories(out / "profiles");
  fs::create_directories(out / "plots");
  {
    auto o = open_out(out / "sections.csv");
    o << "section_id,road_id,direction,start_m,end_m,n_passes,n_vehicles,iri_m_per_km,iso8608_class,"
         "status,gd_n0_m3,objective,mean_spread_m,solve_seconds,alignment_offsets_m\n";
    for (const auto& r : report.sections) {
      const bool p = r.has_profile();
      std::string offs;
      for (const auto& a : r.alignments) offs += (offs.empty() ? "" : ";") + g(a.offset_m, 4);
      o << r.section.section_id << ',' << r.section.road_id << ',' << to_string(r.section.direction) << ','
        << g(r.reported_start_m()) << ',' << g(r.reported_end_m()) << ',' << r.n_passes << ',' << r.n_vehicles << ','
        << (p ? g(r.iri_m_per_km, 6) : "") << ',' << (p && std::isfinite(r.gd_n0_m3) ? to_string(r.iso_class) : "")
        << ',' << r.status << ',' << (p ? g(r.gd_n0_m3, 6) : "") << ',' << g(r.objective, 6) << ','
        << (p ? g(mean_finite(r.spread_m), 6) : "") << ',' << g(r.solve_seconds, 4) << ',' << offs << '\n';
    }
  }
  for (const auto& r : report.sections) {
    if (!r.has_profile()) continue;
    const std::string stem = section_file_stem(r.section.section_id);
    {
      auto o = open_out(out / "profiles" / (stem + ".csv"));
      o << "chainage_m,elevation_m\n";
      for (std::size_t i = 0; i < r.chainage_m.size(); ++i)
        o << g(r.chainage_m[i], 10) << ',' << g(r.elevation_m[i], 10) << '\n';
    }
    auto o = open_out(out / "plots" / (stem + ".svg"));
    o << section_plot_svg(r);
  }
  {
    auto o = open_out(out / "vehicles.csv");
    o << "vehicle_id,model";
    for (auto n : kHalfCarParameterNames) o << ',' << n;
    o << ",m_kg,k_N_per_m,m_over_k_s2,n_sections,objective,known\n";
    for (const auto& c : book.all()) {
      o << c.vehicle_id << ',' << to_string(c.model);
      if (const auto* hc = std::get_if<HalfCarParameters>(&c.parameters.parameters)) {
        for (double v : to_array(*hc)) o << ',' << g(v);
        o << ",,,";
      } else {
        const auto& sm = std::get<SprungMassParameters>(c.parameters.parameters);
        for (std::size_t i = 0; i < kHalfCarParameterCount; ++i) o << ',';
        o << ',' << g(sm.m_kg) << ',' << g(sm.k_N_per_m) << ',' << g(sm.m_kg / sm.k_N_per_m);
      }
      o << ',' << c.n_sections << ',' << g(c.objective, 6) << ',' << (c.known ? "true" : "false") << '\n';
    }
  }
  std::vector<SectionFeature> features;
  for (const auto& r : report.sections) {
    SectionFeature f;
    f.section = r.section;
    f.properties["n_passes"] = r.n_passes;
    f.properties["n_vehicles"] = r.n_vehicles;
    f.properties["status"] = r.status;
    if (r.has_profile()) {
      f.properties["iri_m_per_km"] = r.iri_m_per_km;
      if (std::isfinite(r.gd_n0_m3)) f.properties["iso8608_class"] = to_string(r.iso_class);
    } else {
      f.properties["iri_m_per_km"] = nullptr;
    }
    features.push_back(std::move(f));
  }
  write_sections_geojson(out / "sections.geojson", net, features);
}

}  // namespace roadfleet
