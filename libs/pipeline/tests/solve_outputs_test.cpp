// One export format from both sources: a solve's SectionResult / VehicleCalibration and
// the profile-store records of the same results (what the fleet-solver publishes and the
// store keeps) give the same files: same names, same headers, same GeoJSON keys, and
// they read back to the same profile.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "roadfleet/export/from_store.h"
#include "roadfleet/pipeline/evaluation.h"
#include "roadfleet/pipeline/solve_outputs.h"
#include "roadfleet/vehicle/reference_vehicles.h"
#include "roadfleet/vehicle/vehicle_parameters.h"

namespace roadfleet {
namespace {

namespace fs = std::filesystem;

RoadNetwork one_road() {
  return generate_road_network({smooth_curved_road_spec("R1", {53.3, -6.22}, 30.0, 300.0, 20.0)}).network;
}

/// A solved section on a 0.05 m grid over 100-200 m, three passes.
SectionResult solved_section(const RoadNetwork& net) {
  SectionResult r;
  r.section = *net.find_section("R1/fwd/1");
  r.status = SectionStatus::solved;
  r.spacing_m = 0.05;
  const std::size_t n = 2001;
  r.pass_profiles_m.assign(3, std::vector<double>(n));
  for (std::size_t k = 0; k < n; ++k) {
    const double x = 100.0 + r.spacing_m * static_cast<double>(k);
    r.chainage_m.push_back(x);
    r.elevation_m.push_back(2e-3 * std::sin(0.7 * x) + 1e-3 * std::sin(3.1 * x));
    r.spread_m.push_back(1e-4 * (1.5 + std::sin(0.2 * x)));
    for (std::size_t p = 0; p < 3; ++p)
      r.pass_profiles_m[p][k] = r.elevation_m.back() + (static_cast<double>(p) - 1.0) * r.spread_m.back();
  }
  r.iri_m_per_km = 2.71828;
  r.iso_class = Iso8608Class::B;
  r.gd_n0_m3 = 4.1e-5;
  r.n_passes = 3;
  r.n_vehicles = 3;
  r.vehicle_ids = {"veh-01", "veh-02", "veh-03"};
  r.alignments = {{"p1", "veh-01", 0.12, 0.95, true}, {"p2", "veh-02", -0.05, 0.93, true}, {"p3", "veh-03", 0.0, 0.9, true}};
  r.objective = 0.031;
  r.solve_seconds = 2.5;
  return r;
}

/// The store's record of a published SectionResult (services::to_dds, then to_record).
SectionProfileRecord stored(const SectionResult& r) {
  SectionProfileRecord s;
  s.section_id = r.section.section_id;
  s.road_id = r.section.road_id;
  s.direction = std::string(to_string(r.section.direction));
  s.start_m = r.reported_start_m();
  s.end_m = r.reported_end_m();
  s.spacing_m = r.spacing_m;
  s.elevations_m = r.elevation_m;
  s.pass_spread_m = r.spread_m;
  s.pass_spread_rms_m = spread_rms_m(r.spread_m);
  s.iri_m_per_km = r.iri_m_per_km;
  s.iso8608_class = to_string(r.iso_class);
  s.n_vehicles = static_cast<std::uint32_t>(r.n_vehicles);
  s.n_passes = static_cast<std::uint32_t>(r.n_passes);
  s.vehicle_ids = r.vehicle_ids;
  s.revision = 3;
  s.updated_unix_ns = 1'800'000'000'000'000'000LL;
  return s;
}

VehicleCalibration calibration(std::string id, Vehicle parameters, std::size_t n_sections, double objective) {
  VehicleCalibration c;
  c.vehicle_id = id;
  c.model = parameters.model();
  c.parameters = std::move(parameters);
  c.parameters.vehicle_id = std::move(id);
  c.n_sections = n_sections;
  c.objective = objective;
  return c;
}

/// The store's record of a published calibration (services::to_dds, then to_record).
VehicleCalibrationRecord stored(const VehicleCalibration& c) {
  const NamedParameters p = named_parameters(c.parameters);
  return {c.vehicle_id, std::string(to_string(c.model)), p.names, p.values, static_cast<std::uint32_t>(c.n_sections),
          c.objective, 2, 1'800'000'000'000'000'000LL};
}

std::set<std::string> files_under(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) names.insert(fs::relative(e.path(), dir).string());
  return names;
}

std::vector<std::vector<std::string>> csv_rows(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(std::move(cells));
  }
  return rows;
}

std::string first_line(const fs::path& p) {
  std::ifstream in(p);
  std::string l;
  std::getline(in, l);
  return l;
}

class SolveOutputs : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("roadfleet_solve_outputs_" + std::to_string(::getpid()));
    fs::remove_all(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

TEST_F(SolveOutputs, SolveAndStoreWriteTheSameFiles) {
  const RoadNetwork net = one_road();
  const SectionResult solved = solved_section(net);
  const std::vector<VehicleCalibration> calibrations{
      calibration("veh-01", {"", kTable1HalfCar}, 4, 0.02),
      calibration("veh-02", {"", SprungMassParameters{0.05, 1.0}}, 2, 0.04)};

  const fs::path from_solve = root_ / "solve", from_store = root_ / "store";
  std::vector<SectionExport> a{to_section_export(solved)};
  std::vector<VehicleExport> av;
  for (const auto& c : calibrations) av.push_back(to_vehicle_export(c));
  std::vector<SectionExport> b{to_section_export(stored(solved))};
  std::vector<VehicleExport> bv;
  for (const auto& c : calibrations) bv.push_back(to_vehicle_export(stored(c)));
  write_export(from_solve, a, av, &net);
  write_export(from_store, b, bv, &net);

  // Same file names, same headers.
  const auto names = files_under(from_solve);
  EXPECT_EQ(names, (std::set<std::string>{"sections.csv", "vehicles.csv", "sections.geojson", "profiles/R1_fwd_1.csv",
                                          "plots/R1_fwd_1.svg", "erd/sections/R1_fwd_1.erd", "erd/roads/R1_fwd.erd",
                                          "iri/iri_10m.csv", "iri/iri_100m.csv", "iri/iri_0.1mi.csv",
                                          "points/R1_fwd.csv"}));
  EXPECT_EQ(files_under(from_store), names);
  for (const char* csv : {"sections.csv", "vehicles.csv", "profiles/R1_fwd_1.csv"})
    EXPECT_EQ(first_line(from_solve / csv), first_line(from_store / csv)) << csv;
  EXPECT_EQ(first_line(from_solve / "profiles/R1_fwd_1.csv"), "chainage_m,elevation_m,spread_m");

  // sections.csv: the contract's nine columns to the letter, the same column count; the
  // provenance columns differ by source (solve: status..offsets; store: revision, time).
  const auto sa = csv_rows(from_solve / "sections.csv"), sb = csv_rows(from_store / "sections.csv");
  ASSERT_EQ(sa.size(), 2u);
  ASSERT_EQ(sb.size(), 2u);
  ASSERT_EQ(sa[1].size(), kSectionsCsvColumns.size());
  ASSERT_EQ(sb[1].size(), kSectionsCsvColumns.size());
  for (std::size_t c = 0; c < 9; ++c) EXPECT_EQ(sa[1][c], sb[1][c]) << kSectionsCsvColumns[c];
  EXPECT_EQ(sa[1][0] + "|" + sa[1][3] + "|" + sa[1][4] + "|" + sa[1][7] + "|" + sa[1][8], "R1/fwd/1|100|200|2.71828|B");
  for (const char* col : {"pass_spread_rms_m", "vehicle_ids"}) {
    const auto c = static_cast<std::size_t>(std::find(kSectionsCsvColumns.begin(), kSectionsCsvColumns.end(), col) -
                                            kSectionsCsvColumns.begin());
    EXPECT_EQ(sa[1][c], sb[1][c]) << col;
    EXPECT_FALSE(sa[1][c].empty()) << col;
  }
  EXPECT_EQ(sa[1][9], "solved");
  EXPECT_EQ(sb[1][9], "");
  const auto revision = static_cast<std::size_t>(
      std::find(kSectionsCsvColumns.begin(), kSectionsCsvColumns.end(), "revision") - kSectionsCsvColumns.begin());
  EXPECT_EQ(sa[1][revision], "");
  EXPECT_EQ(sb[1][revision], "3");

  // Profiles read back (evaluation's reader) to the same grid and values.
  const RoadProfile pa = read_profile_csv(from_solve / "profiles/R1_fwd_1.csv");
  const RoadProfile pb = read_profile_csv(from_store / "profiles/R1_fwd_1.csv");
  EXPECT_NEAR(pa.start_m, 100.0, 1e-9);
  EXPECT_NEAR(pa.spacing_m, 0.05, 1e-9);
  EXPECT_EQ(pa.start_m, pb.start_m);
  EXPECT_EQ(pa.spacing_m, pb.spacing_m);
  ASSERT_EQ(pa.elevation_m.size(), solved.elevation_m.size());
  EXPECT_EQ(pa.elevation_m, pb.elevation_m);
  for (std::size_t k = 0; k < pa.elevation_m.size(); ++k)
    ASSERT_NEAR(pa.elevation_m[k], solved.elevation_m[k], 1e-12) << k;

  // vehicles.csv: same rows but for known (solve) and revision/time (store).
  const auto va = csv_rows(from_solve / "vehicles.csv"), vb = csv_rows(from_store / "vehicles.csv");
  ASSERT_EQ(va.size(), 3u);
  ASSERT_EQ(vb.size(), 3u);
  const std::size_t n_cols = va[0].size();
  for (std::size_t r = 1; r < 3; ++r) {
    ASSERT_EQ(va[r].size(), n_cols);
    ASSERT_EQ(vb[r].size(), n_cols);
    for (std::size_t c = 0; c + 3 < n_cols; ++c) EXPECT_EQ(va[r][c], vb[r][c]) << va[0][c];
  }
  EXPECT_EQ(va[1][2], "16200");          // ms_kg
  EXPECT_EQ(va[2][n_cols - 6], "0.05");  // m_over_k_s2 of the sprung mass

  // sections.geojson: same keys, same geometry.
  const auto ga = nlohmann::json::parse(std::ifstream(from_solve / "sections.geojson"));
  const auto gb = nlohmann::json::parse(std::ifstream(from_store / "sections.geojson"));
  ASSERT_EQ(ga["features"].size(), 1u);
  ASSERT_EQ(gb["features"].size(), 1u);
  EXPECT_EQ(ga["features"][0]["geometry"], gb["features"][0]["geometry"]);
  std::set<std::string> ka, kb;
  for (const auto& [k, v] : ga["features"][0]["properties"].items()) ka.insert(k);
  for (const auto& [k, v] : gb["features"][0]["properties"].items()) kb.insert(k);
  EXPECT_EQ(ka, kb);
  EXPECT_EQ(ga["features"][0]["properties"]["iri_m_per_km"], gb["features"][0]["properties"]["iri_m_per_km"]);

  // Plots: the same plot code (spread band in both; the solve also draws its passes).
  std::ifstream sva(from_solve / "plots/R1_fwd_1.svg"), svb(from_store / "plots/R1_fwd_1.svg");
  const std::string plot_a{std::istreambuf_iterator<char>(sva), {}}, plot_b{std::istreambuf_iterator<char>(svb), {}};
  for (const std::string* svg : {&plot_a, &plot_b}) {
    EXPECT_NE(svg->find("R1/fwd/1  IRI 2.72 m/km  class B  3 passes, 3 vehicles"), std::string::npos);
    EXPECT_NE(svg->find("consensus +- spread"), std::string::npos);
  }
  EXPECT_NE(plot_a.find("passes (aligned)"), std::string::npos);
  EXPECT_EQ(plot_b.find("passes (aligned)"), std::string::npos);
}

TEST_F(SolveOutputs, UnsolvedSectionIsARowWithoutProfile) {
  const RoadNetwork net = one_road();
  SectionResult r;
  r.section = *net.find_section("R1/rev/1");
  r.status = SectionStatus::insufficient_vehicles;
  r.n_passes = 2;
  r.n_vehicles = 1;
  r.iso_class = Iso8608Class::C;  // meaningless without a profile: not written
  r.message = "1 distinct vehicle(s); 3 needed";
  const SectionExport e = to_section_export(r);
  EXPECT_FALSE(e.has_profile());
  EXPECT_EQ(e.start_m, 100.0);
  EXPECT_TRUE(e.iso8608_class.empty());
  EXPECT_TRUE(std::isnan(e.iri_m_per_km));
  const auto line = sections_csv(std::vector{e});
  EXPECT_NE(line.find("\nR1/rev/1,R1,rev,100,200,2,1,,,insufficient_vehicles,"), std::string::npos) << line;
  // Why, in the last column (the operator's question about a section without a profile).
  EXPECT_NE(line.find(",1 distinct vehicle(s); 3 needed\n"), std::string::npos) << line;
}

}  // namespace
}  // namespace roadfleet
