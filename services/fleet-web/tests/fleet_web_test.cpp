// fleet-web without DDS: the view, the JSON/GeoJSON/CSV it serves, and the HTTP routes
// on a real socket (127.0.0.1, any free port) with cpp-httplib's client.
#include <gtest/gtest.h>
#include <httplib.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "roadfleet/fleet_web/fleet_view.h"
#include "roadfleet/fleet_web/web_json.h"
#include "roadfleet/fleet_web/web_server.h"
#include "roadfleet/geo/road_network.h"

namespace rf = roadfleet;
using namespace roadfleet::fleet_web;
using nlohmann::json;

namespace {

rf::GeneratedNetwork network_1km() {
  return rf::generate_road_network({rf::smooth_curved_road_spec("R1", {53.3, -6.22}, 30.0, 1000.0, 60.0)});
}

fleet::SectionProfile profile(const std::string& road, const std::string& dir, int k, double iri, std::uint32_t rev,
                              std::uint32_t seed = 1) {
  fleet::SectionProfile s;
  s.section_id(road + "/" + dir + "/" + std::to_string(k));
  s.road_id(road);
  s.direction(dir);
  s.start_m(100.0 * k);
  s.end_m(100.0 * (k + 1));
  s.spacing_m(0.25);
  std::mt19937 gen(seed);
  std::normal_distribution<double> n(0.0, 2e-3);
  std::vector<double> z(400), spread(400);
  for (auto& v : z) v = n(gen);
  for (auto& v : spread) v = 1e-3;
  s.elevations_m(z);
  s.pass_spread_m(spread);
  s.pass_spread_rms_m(1e-3);
  s.iri_m_per_km(iri);
  s.iso8608_class("B");
  s.n_vehicles(4);
  s.n_passes(6);
  s.vehicle_ids({"veh-01", "veh-02", "veh-03", "veh-04"});
  s.revision(rev);
  s.updated_unix_ns(1'700'000'000'000'000'000LL + rev);
  return s;
}

fleet::VehicleCalibration calibration(const std::string& id, std::uint32_t rev) {
  fleet::VehicleCalibration c;
  c.vehicle_id(id);
  c.model("sprung_mass");
  c.parameter_names({"m_kg", "k_N_per_m"});
  c.parameters({1200.0, 4.0e5});
  c.n_sections(3);
  c.objective(0.01);
  c.revision(rev);
  c.updated_unix_ns(5);
  return c;
}

}  // namespace

TEST(FleetView, KeepsTheNewestRevisionAndEveryRevisionSeen) {
  FleetView view;
  EXPECT_EQ(view.put(profile("R1", "fwd", 0, 2.0, 1)), "");
  EXPECT_EQ(view.put(profile("R1", "fwd", 0, 2.5, 3)), "");
  EXPECT_EQ(view.put(profile("R1", "fwd", 0, 9.0, 2)), "");  // older: stale, ignored
  EXPECT_EQ(view.version(), 2u);
  ASSERT_TRUE(view.section("R1/fwd/0"));
  EXPECT_DOUBLE_EQ(view.section("R1/fwd/0")->iri_m_per_km, 2.5);
  const auto seen = view.revisions_seen("R1/fwd/0");
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].revision, 1u);
  EXPECT_EQ(seen[1].revision, 3u);
  EXPECT_EQ(view.counters().profiles_stale, 1u);
}

TEST(FleetView, RejectsBadSamplesNamingTheField) {
  FleetView view;
  auto bad = profile("R1", "up", 0, 2.0, 1);
  const std::string why = view.put(bad);
  EXPECT_NE(why.find("direction"), std::string::npos) << why;
  auto c = calibration("veh-01", 1);
  c.parameters({1.0});
  EXPECT_FALSE(view.put(c).empty());
  EXPECT_EQ(view.version(), 0u);
  EXPECT_TRUE(view.sections().empty());
  EXPECT_EQ(view.counters().profiles_rejected, 1u);
  EXPECT_EQ(view.counters().calibrations_rejected, 1u);
}

TEST(FleetView, HealthKeepsTheLatestPerService) {
  FleetView view;
  fleet::Health h;
  h.service_id("profile-store-1");
  h.service_kind("profile-store");
  h.state("running");
  h.unix_ns(200);
  view.put(h, 1000);
  EXPECT_EQ(view.health_version(), 1u);
  EXPECT_EQ(view.version(), 0u);  // sections and calibrations only
  h.state("starting");
  h.unix_ns(100);  // older sample arriving late
  view.put(h, 1001);
  ASSERT_EQ(view.services().size(), 1u);
  EXPECT_EQ(view.services()[0].state, "running");
}

TEST(IriBands, BandsAndChecks) {
  const auto b = IriBands::defaults();
  EXPECT_EQ(b.check(), "");
  EXPECT_EQ(b.band_of(0.0), 0);
  EXPECT_EQ(b.band_of(1.49), 0);
  EXPECT_EQ(b.band_of(1.5), 1);
  EXPECT_EQ(b.band_of(2.69), 1);
  EXPECT_EQ(b.band_of(5.0), 3);
  EXPECT_EQ(b.band_of(60.0), 4);
  EXPECT_EQ(b.band_of(NAN), -1);
  IriBands bad = b;
  bad.limits_m_per_km = {2.0, 1.0, 3.0, 4.0};
  EXPECT_NE(bad.check().find("increasing"), std::string::npos);
  bad = b;
  bad.colours.pop_back();
  EXPECT_NE(bad.check().find("colours"), std::string::npos);
}

TEST(WebJson, SectionsGeoJsonOnTheRoadGeometry) {
  const auto net = network_1km();
  std::vector<rf::SectionProfileRecord> recs;
  FleetView view;
  view.put(profile("R1", "fwd", 2, 1.0, 1));
  view.put(profile("R1", "rev", 2, 3.0, 1));
  view.put(profile("R9", "fwd", 0, 3.0, 1));  // not on the network
  const auto all = view.sections();
  const json fc = sections_geojson(net.network, all, IriBands::defaults());
  ASSERT_EQ(fc["features"].size(), 2u);
  ASSERT_EQ(fc["not_in_network"].size(), 1u);
  EXPECT_EQ(fc["not_in_network"][0], "R9/fwd/0");
  for (const auto& f : fc["features"]) {
    EXPECT_EQ(f["geometry"]["type"], "LineString");
    // 100 m of road with vertices every 5 m: ~21 points.
    EXPECT_GE(f["geometry"]["coordinates"].size(), 20u);
    const int band = f["properties"]["iri_band"];
    EXPECT_EQ(band, f["properties"]["direction"] == "fwd" ? 0 : 2);
  }
  // rev runs against the vertex order: its first point is fwd's last.
  const auto& a = fc["features"][0]["geometry"]["coordinates"];
  const auto& b = fc["features"][1]["geometry"]["coordinates"];
  EXPECT_NEAR(a.front()[0].get<double>(), b.back()[0].get<double>(), 1e-12);
  const std::string csv = sections_csv(all);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);  // header + 3 rows
  EXPECT_EQ(csv.rfind("section_id,road_id,direction,start_m,end_m", 0), 0u);
}

class WebServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    view_ = std::make_unique<FleetView>(network_1km().network);
    view_->put(profile("R1", "fwd", 0, 1.2, 1));
    view_->put(profile("R1", "fwd", 1, 3.1, 2));
    view_->put(profile("R1", "rev", 1, 5.0, 1));
    view_->put(calibration("veh-01", 1));
    WebOptions o;
    o.static_dir = std::string(ROADFLEET_SOURCE_DIR) + "/services/fleet-web/web";
    o.leaflet_dir = "/usr/share/javascript/leaflet";
    server_ = std::make_unique<WebServer>(*view_, o, [this](const std::string& id) {
      ++history_calls_;
      if (store_down_) throw std::runtime_error("no reply within 3000 ms");
      std::vector<rf::SectionProfileRecord> v;
      if (id != "R1/fwd/1") return v;
      for (std::uint32_t rev : {1u, 2u}) {
        rf::SectionProfileRecord r;
        r.section_id = id;
        r.revision = rev;
        r.iri_m_per_km = rev == 1 ? 2.0 : 3.1;
        v.push_back(r);
      }
      return v;
    });
    port_ = server_->bind("127.0.0.1", 0);
    server_->start();
    client_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
  }
  void TearDown() override { server_->stop(); }

  json get_json(const std::string& path, int expect_status = 200) {
    auto res = client_->Get(path);
    EXPECT_TRUE(res) << path;
    if (!res) return {};
    EXPECT_EQ(res->status, expect_status) << path << ": " << res->body;
    return json::parse(res->body);
  }

  std::unique_ptr<FleetView> view_;
  std::unique_ptr<WebServer> server_;
  std::unique_ptr<httplib::Client> client_;
  int port_ = 0;
  int history_calls_ = 0;
  bool store_down_ = false;
};

TEST_F(WebServerTest, ListsFiltersAndGeoJson) {
  EXPECT_EQ(get_json("/api/sections").size(), 3u);
  EXPECT_EQ(get_json("/api/sections?iri_min=3").size(), 2u);
  EXPECT_EQ(get_json("/api/sections?iri_min=3&iri_max=4").size(), 1u);
  EXPECT_EQ(get_json("/api/sections?direction=rev").size(), 1u);
  EXPECT_EQ(get_json("/api/sections?road=R2").size(), 0u);
  const json bad = get_json("/api/sections?iri_min=abc", 400);
  EXPECT_NE(bad["error"].get<std::string>().find("iri_min"), std::string::npos);
  EXPECT_NE(get_json("/api/sections?direction=up", 400)["error"].get<std::string>().find("direction"),
            std::string::npos);
  const json fc = get_json("/api/sections.geojson?iri_min=3");
  EXPECT_EQ(fc["features"].size(), 2u);
  const json cfg = get_json("/api/config");
  EXPECT_EQ(cfg["iri_bands"].size(), 5u);
  EXPECT_EQ(cfg["tiles_url"], "");  // base tiles off by default: works offline
  EXPECT_EQ(cfg["roads"][0]["road_id"], "R1");
  EXPECT_EQ(get_json("/api/roads.geojson")["features"].size(), 1u);
  auto csv = client_->Get("/api/sections.csv");
  ASSERT_TRUE(csv);
  EXPECT_EQ(std::count(csv->body.begin(), csv->body.end(), '\n'), 4);
}

TEST_F(WebServerTest, SectionProfilePlotAndErrors) {
  const json s = get_json("/api/section?id=R1/fwd/1");
  EXPECT_EQ(s["revision"], 2);
  EXPECT_EQ(s["elevations_m"].size(), 400u);
  EXPECT_DOUBLE_EQ(s["chainage_m"][1].get<double>(), 100.25);
  EXPECT_EQ(s["iri_band"], 2);
  EXPECT_TRUE(s["iri_interval_m_per_km"].is_null());
  auto svg = client_->Get("/api/section/plot.svg?id=R1%2Ffwd%2F1");
  ASSERT_TRUE(svg);
  EXPECT_EQ(svg->status, 200);
  EXPECT_NE(svg->body.find("<svg"), std::string::npos);
  auto csv = client_->Get("/api/section/profile.csv?id=R1/fwd/1");
  ASSERT_TRUE(csv);
  EXPECT_EQ(std::count(csv->body.begin(), csv->body.end(), '\n'), 401);
  EXPECT_NE(get_json("/api/section?id=R1/fwd/7", 404)["error"].get<std::string>().find("R1/fwd/7"), std::string::npos);
  EXPECT_NE(get_json("/api/section", 400)["error"].get<std::string>().find("'id'"), std::string::npos);
}

TEST_F(WebServerTest, HistoryFromTheStoreCachedPerRevisionElseSeenHere) {
  json h = get_json("/api/section/history?id=R1/fwd/1");
  EXPECT_EQ(h["source"], "profile-store");
  ASSERT_EQ(h["revisions"].size(), 2u);
  EXPECT_DOUBLE_EQ(h["revisions"][0]["iri_m_per_km"].get<double>(), 2.0);
  EXPECT_TRUE(h["revisions"][0]["iri_low_m_per_km"].is_null());  // the store's record carries none
  get_json("/api/section/history?id=R1/fwd/1");
  EXPECT_EQ(history_calls_, 1);  // same latest revision: cached
  view_->put(profile("R1", "fwd", 1, 3.3, 3));
  h = get_json("/api/section/history?id=R1/fwd/1");
  EXPECT_EQ(history_calls_, 2);
  ASSERT_EQ(h["revisions"].size(), 3u);  // store's 1, 2 and revision 3 seen here
  store_down_ = true;
  h = get_json("/api/section/history?id=R1/rev/1");
  EXPECT_EQ(h["source"], "fleet-web");
  EXPECT_NE(h["note"].get<std::string>().find("no reply"), std::string::npos);
  ASSERT_EQ(h["revisions"].size(), 1u);
  EXPECT_EQ(server_->history_queries_failed(), 1u);
  // The interval of a revision seen here reaches the history plot's bars.
  auto with_interval = profile("R1", "rev", 1, 5.5, 2);
  with_interval.iri_low_m_per_km(4.9);
  with_interval.iri_high_m_per_km(6.1);
  view_->put(with_interval);
  h = get_json("/api/section/history?id=R1/rev/1");
  ASSERT_EQ(h["revisions"].size(), 2u);
  EXPECT_DOUBLE_EQ(h["revisions"][1]["iri_low_m_per_km"].get<double>(), 4.9);
  EXPECT_DOUBLE_EQ(h["revisions"][1]["iri_high_m_per_km"].get<double>(), 6.1);
}

TEST_F(WebServerTest, VersionVehiclesAndStaticFiles) {
  const auto v0 = get_json("/api/version")["version"].get<std::uint64_t>();
  view_->put(calibration("veh-02", 1));
  EXPECT_EQ(get_json("/api/version")["version"].get<std::uint64_t>(), v0 + 1);
  const json veh = get_json("/api/vehicles");
  ASSERT_EQ(veh.size(), 2u);
  EXPECT_DOUBLE_EQ(veh[0]["parameters"]["m_kg"].get<double>(), 1200.0);
  auto page = client_->Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("leaflet/leaflet.js"), std::string::npos);
  auto js = client_->Get("/leaflet/leaflet.js");
  ASSERT_TRUE(js);
  EXPECT_EQ(js->status, 200);
  EXPECT_GT(js->body.size(), 10000u);
  auto missing = client_->Get("/../CMakeLists.txt");
  ASSERT_TRUE(missing);
  EXPECT_NE(missing->status, 200);
}
