// The export files: columns, absent values, quoting, profiles, vehicles, GeoJSON, plot,
// store records as exports, the SVG renderer.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "roadfleet/export/export_files.h"
#include "roadfleet/export/from_store.h"
#include "roadfleet/export/section_plot.h"
#include "roadfleet/export/svg_plot.h"
#include "roadfleet/vehicle/half_car.h"

namespace roadfleet {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

SectionExport profiled_section() {
  SectionExport s;
  s.section_id = "R1/fwd/1";
  s.road_id = "R1";
  s.direction = "fwd";
  s.start_m = 100;
  s.end_m = 100.2;
  s.n_passes = 4;
  s.n_vehicles = 3;
  s.vehicle_ids = {"veh-01", "veh-02", "veh-03"};
  s.iri_m_per_km = 2.345678;
  s.iso8608_class = "B";
  s.chainage_m = {100, 100.1, 100.2};
  s.elevation_m = {1e-3, -2e-3, 0.5e-3};
  s.spread_m = {1e-4, 2e-4, 2e-4};
  s.pass_spread_rms_m = spread_rms_m(s.spread_m);
  s.iri_low_m_per_km = 2.1;
  s.iri_high_m_per_km = 2.6;
  s.flags = {"few_vehicles"};
  return s;
}

TEST(ExportFiles, FileStemReplacesSeparators) {
  EXPECT_EQ(section_file_stem("R1/fwd/3"), "R1_fwd_3");
  EXPECT_EQ(section_file_stem("a\\b/c"), "a_b_c");
}

TEST(ExportFiles, SectionsCsvHeaderAndAbsentCells) {
  SectionExport bare;  // no profile, nothing known but the id and the counts
  bare.section_id = "R1/rev/0";
  bare.road_id = "R1";
  bare.direction = "rev";
  bare.end_m = 100;
  bare.n_passes = 1;
  bare.n_vehicles = 1;
  const std::vector<SectionExport> rows{profiled_section(), bare};
  const auto l = lines_of(sections_csv(rows));
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[0],
            "section_id,road_id,direction,start_m,end_m,n_passes,n_vehicles,iri_m_per_km,iso8608_class,status,gd_n0_m3,"
            "objective,solve_seconds,alignment_offsets_m,pass_spread_rms_m,vehicle_ids,revision,"
            "updated_unix_ns,iri_low_m_per_km,iri_high_m_per_km,flags,message");
  // RMS spread sqrt((1+4+4)/3) e-4 = 1.732..e-4; interval and flags as given
  EXPECT_EQ(l[1], "R1/fwd/1,R1,fwd,100,100.2,4,3,2.34568,B,,,,,,0.000173205,veh-01;veh-02;veh-03,,,2.1,2.6,few_vehicles,");
  EXPECT_EQ(l[2], "R1/rev/0,R1,rev,0,100,1,1,,,,,,,,,,,,,,,");
}

TEST(ExportFiles, SectionsCsvProvenanceAndQuoting) {
  SectionExport s = profiled_section();
  s.status = "solved";
  s.gd_n0_m3 = 3.2e-5;
  s.objective = 0.125;
  s.solve_seconds = 1.23456;
  s.alignment_offsets_m = {0.12346, -0.5};
  s.revision = 7;
  s.updated_unix_ns = 1'800'000'000'000'000'001LL;
  s.road_id = "Main St, north";
  s.message = "ISO 8608 class: too short, 100 m";
  const auto l = lines_of(sections_csv(std::vector{s}));
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[1],
            "R1/fwd/1,\"Main St, north\",fwd,100,100.2,4,3,2.34568,B,solved,3.2e-05,0.125,1.235,"
            "0.1235;-0.5,0.000173205,veh-01;veh-02;veh-03,7,1800000000000000001,2.1,2.6,few_vehicles,"
            "\"ISO 8608 class: too short, 100 m\"");
}

TEST(ExportFiles, ProfileCsvWithAndWithoutSpread) {
  SectionExport s = profiled_section();
  EXPECT_EQ(profile_csv(s), "chainage_m,elevation_m,spread_m\n100,0.001,0.0001\n100.1,-0.002,0.0002\n100.2,0.0005,0.0002\n");
  s.spread_m.clear();
  EXPECT_EQ(lines_of(profile_csv(s)).front(), "chainage_m,elevation_m");
  s.spread_m = {1e-4};
  EXPECT_THROW(profile_csv(s), std::invalid_argument);
  s.spread_m.clear();
  s.chainage_m.pop_back();
  EXPECT_THROW(profile_csv(s), std::invalid_argument);
  try {
    profile_csv(SectionExport{.section_id = "R9/fwd/0"});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("R9/fwd/0"), std::string::npos) << e.what();
  }
}

TEST(ExportFiles, VehiclesCsvColumnsForBothModelsAndOthers) {
  VehicleExport hc;
  hc.vehicle_id = "veh-01";
  hc.model = "half_car";
  hc.parameter_names.assign(kHalfCarParameterNames.begin(), kHalfCarParameterNames.end());
  for (std::size_t i = 0; i < kHalfCarParameterCount; ++i) hc.parameters.push_back(1.0 + static_cast<double>(i));
  hc.n_sections = 3;
  hc.objective = 0.5;
  hc.known = false;
  VehicleExport sm;
  sm.vehicle_id = "veh-02";
  sm.model = "sprung_mass";
  sm.parameter_names = {"k_N_per_m", "m_kg", "c_Ns_per_m"};  // any order; an extra name
  sm.parameters = {4e5, 2e4, 100};
  sm.revision = 2;
  sm.updated_unix_ns = 42;
  const auto l = lines_of(vehicles_csv(std::vector{hc, sm}));
  ASSERT_EQ(l.size(), 3u);
  std::string head = "vehicle_id,model";
  for (auto n : kHalfCarParameterNames) head += "," + std::string(n);
  head += ",m_kg,k_N_per_m,c_Ns_per_m,m_over_k_s2,n_sections,objective,known,revision,updated_unix_ns";
  EXPECT_EQ(l[0], head);
  EXPECT_EQ(l[1], "veh-01,half_car,1,2,3,4,5,6,7,8,9,10,11,12,,,,,3,0.5,false,,");
  EXPECT_EQ(l[2], "veh-02,sprung_mass,,,,,,,,,,,,,20000,400000,100,0.05,0,,,2,42");
  sm.parameters.pop_back();
  EXPECT_THROW(vehicles_csv(std::vector{sm}), std::invalid_argument);
}

RoadNetwork one_road() {
  GeneratedRoadSpec spec = smooth_curved_road_spec("R1", {53.3, -6.22}, 30.0, 300.0, 20.0);
  return generate_road_network({spec}).network;
}

TEST(ExportFiles, GeoJsonHasEveryKeyAndReportsUnknownSections) {
  const RoadNetwork net = one_road();
  SectionExport stored = profiled_section();
  stored.revision = 5;
  SectionExport bare;
  bare.section_id = "R1/rev/2";
  bare.road_id = "R1";
  bare.direction = "rev";
  bare.status = "insufficient_vehicles";
  SectionExport stray = bare;
  stray.section_id = "R7/fwd/0";
  std::vector<std::string> missing;
  const auto geo = sections_geojson(net, std::vector{stored, bare, stray}, &missing);
  EXPECT_EQ(missing, std::vector<std::string>{"R7/fwd/0"});
  ASSERT_EQ(geo["features"].size(), 2u);
  const auto& p0 = geo["features"][0]["properties"];
  const auto& p1 = geo["features"][1]["properties"];
  for (const char* key : {"iri_m_per_km", "iso8608_class", "n_passes", "n_vehicles", "status", "revision", "section_id",
                          "start_m", "end_m"}) {
    EXPECT_TRUE(p0.contains(key)) << key;
    EXPECT_TRUE(p1.contains(key)) << key;
  }
  EXPECT_DOUBLE_EQ(p0["iri_m_per_km"].get<double>(), 2.345678);
  EXPECT_EQ(p0["revision"], 5);
  EXPECT_TRUE(p0["status"].is_null());
  EXPECT_TRUE(p1["iri_m_per_km"].is_null());
  EXPECT_TRUE(p1["iso8608_class"].is_null());
  EXPECT_EQ(p1["status"], "insufficient_vehicles");
  EXPECT_EQ(geo["features"][1]["geometry"]["type"], "LineString");
}

TEST(ExportFiles, WriteExportWritesEveryFile) {
  const fs::path out = fs::temp_directory_path() / ("roadfleet_export_" + std::to_string(::getpid()));
  fs::remove_all(out);
  SectionExport bare;
  bare.section_id = "R1/fwd/2";
  const auto net = one_road();
  auto summary = write_export(out, std::vector{profiled_section(), bare}, std::vector<VehicleExport>{}, &net);
  EXPECT_EQ(summary.sections, 2u);
  EXPECT_EQ(summary.profiles, 1u);
  EXPECT_EQ(summary.vehicles, 0u);
  EXPECT_EQ(summary.geojson_features, 2u);
  EXPECT_TRUE(fs::exists(out / "profiles/R1_fwd_1.csv"));
  EXPECT_FALSE(fs::exists(out / "profiles/R1_fwd_2.csv"));
  EXPECT_NE(read_text(out / "plots/R1_fwd_1.svg").find("</svg>"), std::string::npos);
  EXPECT_EQ(lines_of(read_text(out / "vehicles.csv")).size(), 1u);  // header only
  EXPECT_EQ(read_text(out / "sections.csv"), sections_csv(std::vector{profiled_section(), bare}));
  // Without a network: no GeoJSON.
  fs::remove_all(out);
  summary = write_export(out, std::vector{profiled_section()}, std::vector<VehicleExport>{}, nullptr);
  EXPECT_EQ(summary.geojson_features, 0u);
  EXPECT_FALSE(fs::exists(out / "sections.geojson"));
  EXPECT_TRUE(fs::exists(out / "sections.csv"));
  fs::remove_all(out);
}

TEST(FromStore, RecordBecomesExportOnItsGrid) {
  SectionProfileRecord r;
  r.section_id = "R1/rev/0";
  r.road_id = "R1";
  r.direction = "rev";
  r.start_m = 10.0;
  r.end_m = 10.3;
  r.spacing_m = 0.1;
  r.elevations_m = {1e-3, 2e-3, 3e-3, 4e-3};
  r.pass_spread_m = {1e-4, 1e-4, 1e-4, 1e-4};
  r.pass_spread_rms_m = 1e-4;
  r.iri_m_per_km = 3.5;
  r.iso8608_class = "C";
  r.n_vehicles = 2;
  r.n_passes = 5;
  r.vehicle_ids = {"a", "b"};
  r.revision = 4;
  r.updated_unix_ns = 99;
  const SectionExport e = to_section_export(r);
  ASSERT_EQ(e.chainage_m.size(), 4u);
  EXPECT_DOUBLE_EQ(e.chainage_m[3], 10.3);
  EXPECT_EQ(e.elevation_m, r.elevations_m);
  EXPECT_EQ(e.spread_m, r.pass_spread_m);
  EXPECT_EQ(e.revision, 4u);
  EXPECT_EQ(e.updated_unix_ns, 99);
  EXPECT_TRUE(e.status.empty());
  EXPECT_TRUE(std::isnan(e.objective));
  r.elevations_m.clear();
  const SectionExport none = to_section_export(r);
  EXPECT_FALSE(none.has_profile());
  EXPECT_TRUE(std::isnan(none.iri_m_per_km));
  EXPECT_TRUE(none.iso8608_class.empty());

  VehicleCalibrationRecord c{"veh-9", "sprung_mass", {"m_kg", "k_N_per_m"}, {1.0, 2.0}, 3, 0.25, 6, 7};
  const VehicleExport v = to_vehicle_export(c);
  EXPECT_EQ(v.parameter_names, c.parameter_names);
  EXPECT_EQ(v.parameters, c.parameters);
  EXPECT_EQ(v.revision, 6u);
  EXPECT_FALSE(v.known.has_value());
}

TEST(SectionPlot, BandPassesAndConsensus) {
  SectionExport s = profiled_section();
  s.pass_profiles_m = {{1e-3, -1e-3, 0}, {0, -2e-3, 1e-3}};
  s.status = "solved";
  const std::string svg = section_plot_svg(s);
  EXPECT_NE(svg.find("R1/fwd/1  IRI 2.35 m/km  class B  4 passes, 3 vehicles (solved)"), std::string::npos);
  EXPECT_NE(svg.find("consensus +- spread"), std::string::npos);
  EXPECT_NE(svg.find("passes (aligned)"), std::string::npos);
  // 1 band + 2 passes + consensus = 4 paths (axes and grid are lines and rects).
  std::size_t paths = 0;
  for (auto p = svg.find("<path"); p != std::string::npos; p = svg.find("<path", p + 1)) ++paths;
  EXPECT_EQ(paths, 4u);
  s.pass_profiles_m.clear();
  s.spread_m.clear();
  s.status.clear();
  const std::string bare = section_plot_svg(s);
  EXPECT_EQ(bare.find("spread"), std::string::npos);
  EXPECT_NE(bare.find("3 vehicles</text>"), std::string::npos);
  EXPECT_THROW(section_plot_svg(SectionExport{}), std::invalid_argument);
}

TEST(SvgPlot, NiceTicksAndDocument) {
  const auto t = nice_ticks(0.0, 100.0, 5);
  ASSERT_EQ(t.size(), 6u);
  EXPECT_DOUBLE_EQ(t[1], 20.0);
  const auto u = nice_ticks(-3.2, 4.9, 6);
  EXPECT_DOUBLE_EQ(u.front(), -2.0);
  EXPECT_DOUBLE_EQ(u[1] - u[0], 2.0);
  SvgPlot p;
  p.title = "a < b";
  p.series.push_back({{0, 1, 2}, {0, 1, NAN}, "#000", 1, 1, "line"});
  const std::string svg = render_svg(p);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("a &lt; b"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
}

}  // namespace
}  // namespace roadfleet
