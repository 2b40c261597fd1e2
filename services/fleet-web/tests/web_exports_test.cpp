// fleet-web's profile downloads over HTTP (127.0.0.1, any free port): each format read back
// (ERD with libs/export's reader, IRI recomputed with libs/roughness, points against the
// road geometry), and the lane and network files byte for byte the files `fleetctl
// export` writes (write_export) for the same revisions: one writer.
// libs/roughness (Eigen) before httplib.h: its <resolv.h> defines _res, a name Eigen uses.
#include "roadfleet/roughness/iri.h"

#include <gtest/gtest.h>
#include <httplib.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "roadfleet/export/erd.h"
#include "roadfleet/export/export_files.h"
#include "roadfleet/export/from_store.h"
#include "roadfleet/fleet_web/fleet_view.h"
#include "roadfleet/fleet_web/web_server.h"
#include "roadfleet/geo/road_network.h"

namespace rf = roadfleet;
using namespace roadfleet::fleet_web;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

constexpr double kSpacing = 0.25;

/// Section k of R1 ([100k, 100k + 100) m, 400 samples): a smooth random profile on its own
/// datum (offset_m), revision 1.
fleet::SectionProfile section(const std::string& dir, int k, double offset_m) {
  fleet::SectionProfile s;
  s.section_id("R1/" + dir + "/" + std::to_string(k));
  s.road_id("R1");
  s.direction(dir);
  s.start_m(100.0 * k);
  s.end_m(100.0 * (k + 1));
  s.spacing_m(kSpacing);
  std::mt19937 gen(17 + k + (dir == "rev" ? 100 : 0));
  std::normal_distribution<double> n(0.0, 1e-3);
  std::vector<double> z(400);
  double slope = 0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    slope = 0.95 * slope + n(gen);  // a random walk of the slope: IRI of a few m/km
    z[i] = (i ? z[i - 1] : offset_m) + slope * kSpacing;
  }
  s.elevations_m(z);
  s.pass_spread_m(std::vector<double>(400, 1e-3));
  s.pass_spread_rms_m(1e-3);
  s.iri_m_per_km(3.0);
  s.iso8608_class("B");
  s.n_vehicles(4);
  s.n_passes(6);
  s.vehicle_ids({"veh-01", "veh-02", "veh-03", "veh-04"});
  s.revision(1);
  s.updated_unix_ns(1'797'000'000'000'000'000LL);  // 2026-12-11
  return s;
}

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

std::string file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  EXPECT_TRUE(in.good()) << p;
  return {std::istreambuf_iterator<char>(in), {}};
}

class WebExportsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    net_ = rf::generate_road_network({rf::smooth_curved_road_spec("R1", {53.3, -6.22}, 30.0, 1000.0, 60.0)}).network;
    view_ = std::make_unique<FleetView>(net_);
    // R1 fwd: sections 0, 1, 2 and 4 (3 missing: two runs); rev: section 1.
    for (int k : {0, 1, 2, 4}) ASSERT_EQ(view_->put(section("fwd", k, 0.01 * k)), "");
    ASSERT_EQ(view_->put(section("rev", 1, -0.02)), "");
    WebOptions o;
    o.static_dir = std::string(ROADFLEET_SOURCE_DIR) + "/services/fleet-web/web";
    o.leaflet_dir = "/usr/share/javascript/leaflet";
    server_ = std::make_unique<WebServer>(*view_, o);
    client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->bind("127.0.0.1", 0));
    server_->start();
  }
  void TearDown() override {
    server_->stop();
    if (!dir_.empty()) fs::remove_all(dir_);
  }

  /// The body of a GET, expecting `status`; the attachment's file name in *file_name.
  std::string get(const std::string& path, int status = 200, std::string* file_name = nullptr) {
    auto res = client_->Get(path);
    EXPECT_TRUE(res) << path;
    if (!res) return {};
    EXPECT_EQ(res->status, status) << path << ": " << res->body;
    if (file_name) {
      const std::string cd = res->get_header_value("Content-Disposition");
      const auto a = cd.find("filename=\"");
      *file_name = a == std::string::npos ? "" : cd.substr(a + 10, cd.find('"', a + 10) - a - 10);
    }
    return res->body;
  }
  std::string error_of(const std::string& path, int status) { return json::parse(get(path, status))["error"]; }

  /// What `fleetctl export` writes for the sections fleet-web holds.
  fs::path exported() {
    dir_ = fs::temp_directory_path() / ("roadfleet_web_exports_" + std::to_string(::getpid()));
    std::vector<rf::SectionExport> sections;
    for (const auto& r : view_->sections()) sections.push_back(rf::to_section_export(r));
    rf::write_export(dir_, sections, {}, &net_);
    return dir_;
  }

  rf::RoadNetwork net_;
  std::unique_ptr<FleetView> view_;
  std::unique_ptr<WebServer> server_;
  std::unique_ptr<httplib::Client> client_;
  fs::path dir_;
};

TEST_F(WebExportsTest, SectionDownloadsReadBack) {
  const auto rec = *view_->section("R1/fwd/1");
  std::string name;
  // ERD: the profile in mm on road chainage.
  std::istringstream erd_in(get("/api/section/profile.erd?id=R1/fwd/1", 200, &name));
  EXPECT_EQ(name, "R1_fwd_1.erd");
  const rf::ErdFile erd = rf::read_erd(erd_in, name);
  ASSERT_EQ(erd.n_points, 400u);
  EXPECT_NEAR(erd.interval, kSpacing, 1e-12);
  EXPECT_NEAR(erd.start(), 100.0, 1e-9);
  EXPECT_EQ(erd.units.at(0), "mm");
  EXPECT_NE(erd.keywords.at("TITLE").find("R1/fwd/1"), std::string::npos);
  EXPECT_EQ(erd.keywords.at("DATE"), "11/Dec/2026");
  double worst = 0;
  for (std::size_t k = 0; k < 400; ++k) worst = std::max(worst, std::abs(erd.values[0][k] * 1e-3 - rec.elevations_m[k]));
  EXPECT_LT(worst, 0.51e-7);  // %.4f mm

  // IRI per interval, recomputed from the samples (the last step extended to 200 m, iri_report.h).
  std::vector<double> x(401), z(rec.elevations_m);
  for (std::size_t k = 0; k < 401; ++k) x[k] = 100.0 + kSpacing * static_cast<double>(k);
  z.push_back(2 * z[399] - z[398]);
  for (const auto& [interval, n] : std::vector<std::pair<std::string, std::size_t>>{{"10m", 10}, {"100m", 1}, {"0.1mi", 0}}) {
    const auto rows = csv_rows(get("/api/section/iri.csv?id=R1/fwd/1&interval=" + interval, 200, &name));
    EXPECT_EQ(name, "R1_fwd_1_iri_" + interval + ".csv");
    ASSERT_EQ(rows.size(), 1 + n) << interval;  // 0.1 mi: no whole interval in 100-200 m
    EXPECT_EQ(rows[0].at(5), "iri_m_per_km");
    const auto expected = rf::iri_segments(x, z, interval == "10m" ? 10.0 : 100.0, 100.0);
    for (std::size_t i = 1; i < rows.size(); ++i) {
      const double iri = std::stod(rows[i][5]);
      EXPECT_NEAR(std::stod(rows[i][3]), 100.0 + (interval == "10m" ? 10.0 : 100.0) * double(i - 1), 1e-9);
      EXPECT_NEAR(iri, expected.at(i - 1).iri_m_per_km, 2e-5 * iri) << interval << " " << i;
      EXPECT_GT(iri, 0.5);
      EXPECT_NEAR(std::stod(rows[i][6]), iri * 63.36, 2e-5 * iri * 63.36);
      EXPECT_EQ(rows[i][7], "R1/fwd/1");
    }
  }
  // Points: every sample with its position on the road.
  const auto points = csv_rows(get("/api/section/points.csv?id=R1/fwd/1", 200, &name));
  EXPECT_EQ(name, "R1_fwd_1_points.csv");
  ASSERT_EQ(points.size(), 401u);
  EXPECT_EQ(points[0], (std::vector<std::string>{"section_id", "chainage_m", "lat_deg", "lon_deg", "elevation_m"}));
  for (std::size_t i : {std::size_t{1}, std::size_t{200}, std::size_t{400}}) {
    const double xi = std::stod(points[i][1]);
    EXPECT_NEAR(xi, 100.0 + kSpacing * double(i - 1), 1e-9);
    const rf::GeoPoint g = rf::point_at_chainage(net_.roads().front(), xi);
    EXPECT_NEAR(std::stod(points[i][2]), g.lat_deg, 1e-8);
    EXPECT_NEAR(std::stod(points[i][3]), g.lon_deg, 1e-8);
    EXPECT_NEAR(std::stod(points[i][4]), rec.elevations_m[i - 1], 1e-10);  // %.10g of < 0.1 m
  }

  // Bad parameters name themselves; unknown sections are 404.
  EXPECT_NE(error_of("/api/section/iri.csv?id=R1/fwd/1&interval=5m", 400).find("'interval': expected one of 10m, 100m, 0.1mi"),
            std::string::npos);
  EXPECT_NE(error_of("/api/section/iri.csv?id=R1/fwd/1", 400).find("'interval' missing"), std::string::npos);
  EXPECT_NE(error_of("/api/section/profile.erd?id=R1/fwd/3", 404).find("R1/fwd/3"), std::string::npos);
}

TEST_F(WebExportsTest, LaneAndNetworkFilesAreTheBytesOfFleetctlExport) {
  const fs::path out = exported();
  std::string name;
  EXPECT_EQ(get("/api/section/profile.erd?id=R1/fwd/4"), file_text(out / "erd/sections/R1_fwd_4.erd"));
  // The fwd lane has a gap at section 3: two runs, the part is required.
  EXPECT_NE(error_of("/api/road/profile.erd?road=R1&direction=fwd", 400).find("'part' missing (expected 1..2)"),
            std::string::npos);
  const std::string part1 = get("/api/road/profile.erd?road=R1&direction=fwd&part=1", 200, &name);
  EXPECT_EQ(name, "R1_fwd_part1.erd");
  EXPECT_EQ(part1, file_text(out / "erd/roads/R1_fwd_part1.erd"));
  EXPECT_EQ(get("/api/road/profile.erd?road=R1&direction=fwd&part=2", 200, &name),
            file_text(out / "erd/roads/R1_fwd_part2.erd"));
  EXPECT_EQ(name, "R1_fwd_part2.erd");
  EXPECT_NE(error_of("/api/road/profile.erd?road=R1&direction=fwd&part=3", 400).find("expected 1..2, got 3"),
            std::string::npos);
  EXPECT_EQ(get("/api/road/profile.erd?road=R1&direction=rev", 200, &name), file_text(out / "erd/roads/R1_rev.erd"));
  EXPECT_EQ(name, "R1_rev.erd");
  // Part 1 read back: sections 0-2 joined, datums matched (no step at the joins).
  std::istringstream in(part1);
  const rf::ErdFile erd = rf::read_erd(in, "R1_fwd_part1.erd");
  ASSERT_EQ(erd.n_points, 1200u);
  EXPECT_NEAR(erd.start(), 0.0, 1e-9);
  double worst_step = 0;
  for (std::size_t k = 1; k < erd.n_points; ++k)
    worst_step = std::max(worst_step, std::abs(erd.values[0][k] - erd.values[0][k - 1]));
  EXPECT_LT(worst_step, 5.0);  // mm per 0.25 m; the sections' datums differ by 10 mm
  for (const char* interval : {"10m", "100m", "0.1mi"}) {
    EXPECT_EQ(get(std::string("/api/road/iri.csv?interval=") + interval, 200, &name),
              file_text(out / "iri" / ("iri_" + std::string(interval) + ".csv")));
    EXPECT_EQ(name, "iri_" + std::string(interval) + ".csv");
  }
  // A lane's IRI rows are the network file's rows of that lane.
  const auto all = csv_rows(file_text(out / "iri/iri_10m.csv"));
  const auto rev = csv_rows(get("/api/road/iri.csv?road=R1&direction=rev&interval=10m", 200, &name));
  EXPECT_EQ(name, "R1_rev_iri_10m.csv");
  std::vector<std::vector<std::string>> want{all[0]};
  for (const auto& r : all)
    if (r.size() > 1 && r[1] == "rev") want.push_back(r);
  EXPECT_EQ(rev, want);
  EXPECT_EQ(rev.size(), 11u);
  EXPECT_EQ(get("/api/road/points.csv?road=R1&direction=fwd", 200, &name), file_text(out / "points/R1_fwd.csv"));
  EXPECT_EQ(name, "R1_fwd.csv");
  EXPECT_EQ(csv_rows(file_text(out / "points/R1_fwd.csv")).size(), 1u + 1600u);

  EXPECT_NE(error_of("/api/road/points.csv?road=R9&direction=fwd", 404).find("R9"), std::string::npos);
  EXPECT_NE(error_of("/api/road/profile.erd?direction=fwd", 400).find("'road' missing"), std::string::npos);
  EXPECT_NE(error_of("/api/road/profile.erd?road=R1&direction=up", 400).find("'direction'"), std::string::npos);
  EXPECT_NE(error_of("/api/road/profile.erd?road=R1&direction=fwd&part=x", 400).find("'part'"), std::string::npos);
}

TEST_F(WebExportsTest, SectionPageLinksEveryDownload) {
  const json d = json::parse(get("/api/section/downloads?id=R1/fwd/4"));
  ASSERT_EQ(d["section"].size(), 5u);  // ERD, IRI x 3, points
  ASSERT_EQ(d["lane"].size(), 5u);
  EXPECT_EQ(d["lane"][0]["kind"], "erd");
  EXPECT_EQ(d["lane"][0]["file_name"], "R1_fwd_part2.erd");  // the run holding section 4
  for (const auto& group : {d["section"], d["lane"]})
    for (const auto& link : group) {
      std::string name;
      const std::string body = get("/" + link["href"].get<std::string>(), 200, &name);
      EXPECT_EQ(name, link["file_name"]) << link;
      EXPECT_FALSE(body.empty()) << link;
    }
}

}  // namespace
