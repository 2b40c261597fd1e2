// The profile store's query answers (no DDS): every kind, status codes, argument errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include "roadfleet/profile_store/query_handler.h"
#include "roadfleet/services/store_records.h"

using namespace roadfleet;
using namespace roadfleet::profile_store;
using roadfleet::services::status_of;

namespace {

fleet::Query query(const std::string& kind, std::vector<std::pair<std::string, std::string>> args = {}) {
  fleet::Query q;
  q.correlation_id("c-1");
  q.client_id("test");
  q.kind(kind);
  std::vector<fleet::Argument> a;
  for (auto& [n, v] : args) {
    fleet::Argument x;
    x.name(n);
    x.value(v);
    a.push_back(x);
  }
  q.arguments(a);
  return q;
}

class QueryHandlerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    file_ = std::filesystem::temp_directory_path() /
            ("roadfleet_qh_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".sqlite");
    std::filesystem::remove(file_);
    store_ = std::make_unique<ProfileStore>(file_);
    // A generated 1 km road: 10 sections per direction, boxes from the geometry.
    const auto net = generate_road_network({smooth_curved_road_spec("R1", {53.3, -6.22}, 45.0, 1000.0)}).network;
    for (const auto& sec : net.all_sections()) {
      SectionProfileRecord r;
      r.section_id = sec.section_id;
      r.road_id = sec.road_id;
      r.direction = std::string(to_string(sec.direction));
      r.start_m = sec.start_m;
      r.end_m = sec.end_m;
      r.spacing_m = 1.0;
      r.elevations_m.assign(100, 1e-3 * static_cast<double>(sec.index));
      r.iri_m_per_km = 1.0 + 0.25 * static_cast<double>(sec.index);
      r.iso8608_class = "A";
      r.revision = 1;
      r.bbox = section_bbox(net, sec.section_id);
      ASSERT_TRUE(r.bbox);
      ASSERT_TRUE(store_->put_section(r));
      boxes_[sec.section_id] = *r.bbox;
    }
    auto r2 = *store_->section("R1/fwd/3");
    r2.revision = 2;
    r2.iri_m_per_km = 9.0;
    ASSERT_TRUE(store_->put_section(r2));
    VehicleCalibrationRecord c{"veh-01", "sprung_mass", {"m_kg", "k_N_per_m"}, {1000, 4e5}, 8, 0.01, 1, 5};
    ASSERT_TRUE(store_->put_calibration(c));
  }
  void TearDown() override {
    store_.reset();
    std::filesystem::remove(file_);
    std::filesystem::remove(file_.string() + "-wal");
    std::filesystem::remove(file_.string() + "-shm");
  }
  fleet::QueryReply ask(const fleet::Query& q) {
    auto r = answer_query(*store_, q);
    EXPECT_TRUE(r);
    EXPECT_EQ(r->correlation_id(), "c-1");
    EXPECT_EQ(r->client_id(), "test");
    return r ? *r : fleet::QueryReply{};
  }
  std::filesystem::path file_;
  std::unique_ptr<ProfileStore> store_;
  std::map<std::string, LatLonBox> boxes_;
};

}  // namespace

TEST_F(QueryHandlerTest, SectionAndHistory) {
  auto r = ask(query("section", {{"section_id", "R1/fwd/3"}}));
  EXPECT_EQ(status_of(r), QueryStatus::kOk);
  ASSERT_EQ(r.profiles().size(), 1u);
  EXPECT_EQ(r.profiles()[0].revision(), 2u);
  EXPECT_DOUBLE_EQ(r.profiles()[0].iri_m_per_km(), 9.0);
  r = ask(query("history", {{"section_id", "R1/fwd/3"}}));
  ASSERT_EQ(r.profiles().size(), 2u);
  EXPECT_EQ(r.profiles()[0].revision(), 1u);
  EXPECT_DOUBLE_EQ(r.profiles()[0].iri_m_per_km(), 1.75);
  r = ask(query("section", {{"section_id", "R1/fwd/99"}}));
  EXPECT_EQ(status_of(r), QueryStatus::kNotFound);
  EXPECT_NE(r.error().find("R1/fwd/99"), std::string::npos);
  EXPECT_EQ(status_of(ask(query("history", {{"section_id", "R2/fwd/0"}}))), QueryStatus::kNotFound);
}

TEST_F(QueryHandlerTest, CollectionsRoadIriAndBox) {
  EXPECT_EQ(ask(query("sections")).profiles().size(), 20u);
  EXPECT_EQ(ask(query("road", {{"road_id", "R1"}})).profiles().size(), 20u);
  const auto none = ask(query("road", {{"road_id", "R2"}}));
  EXPECT_EQ(status_of(none), QueryStatus::kOk);
  EXPECT_TRUE(none.profiles().empty());
  // IRI 1 + 0.25 index: above 2.9 are index 8, 9 in both directions plus fwd/3 (9.0).
  EXPECT_EQ(ask(query("iri_above", {{"iri_m_per_km", "2.9"}})).profiles().size(), 5u);
  // The box of fwd/5 intersects fwd/4..6 and rev/4..6 (neighbours share end points).
  const auto b = boxes_.at("R1/fwd/5");
  const auto r = ask(query("bbox", {{"min_lat", std::to_string(b.min_lat_deg + 1e-7)},
                                    {"min_lon", std::to_string(b.min_lon_deg + 1e-7)},
                                    {"max_lat", std::to_string(b.max_lat_deg - 1e-7)},
                                    {"max_lon", std::to_string(b.max_lon_deg - 1e-7)}}));
  EXPECT_EQ(status_of(r), QueryStatus::kOk);
  std::set<std::string> got;
  for (const auto& p : r.profiles()) got.insert(p.section_id());
  EXPECT_TRUE(got.count("R1/fwd/5") && got.count("R1/rev/5"));
  EXPECT_FALSE(got.count("R1/fwd/0") || got.count("R1/fwd/9"));
  EXPECT_LE(got.size(), 6u);
}

TEST_F(QueryHandlerTest, Vehicles) {
  auto r = ask(query("vehicles"));
  ASSERT_EQ(r.calibrations().size(), 1u);
  EXPECT_EQ(r.calibrations()[0].parameters(), (std::vector<double>{1000, 4e5}));
  EXPECT_EQ(ask(query("vehicles", {{"vehicle_id", "veh-01"}})).calibrations().size(), 1u);
  EXPECT_EQ(status_of(ask(query("vehicles", {{"vehicle_id", "veh-09"}}))), QueryStatus::kNotFound);
}

TEST_F(QueryHandlerTest, BadArgumentsAreStatusOneNamingTheArgument) {
  auto r = ask(query("bbox", {{"min_lat", "abc"}, {"min_lon", "0"}, {"max_lat", "1"}, {"max_lon", "1"}}));
  EXPECT_EQ(status_of(r), QueryStatus::kBadRequest);
  EXPECT_NE(r.error().find("'min_lat'"), std::string::npos) << r.error();
  r = ask(query("bbox", {{"min_lat", "1"}, {"min_lon", "0"}, {"max_lat", "1"}}));
  EXPECT_EQ(status_of(r), QueryStatus::kBadRequest);
  EXPECT_NE(r.error().find("'max_lon': missing"), std::string::npos) << r.error();
  r = ask(query("bbox", {{"min_lat", "2"}, {"min_lon", "0"}, {"max_lat", "1"}, {"max_lon", "1"}}));
  EXPECT_EQ(status_of(r), QueryStatus::kBadRequest);
  r = ask(query("section", {{"sectionid", "R1/fwd/3"}}));
  EXPECT_EQ(status_of(r), QueryStatus::kBadRequest);
  EXPECT_NE(r.error().find("'sectionid'"), std::string::npos) << r.error();
  r = ask(query("iri_above", {{"iri_m_per_km", "1.5x"}}));
  EXPECT_EQ(status_of(r), QueryStatus::kBadRequest);
  EXPECT_NE(r.error().find("'iri_m_per_km'"), std::string::npos) << r.error();
  r = ask(query("sections", {{"road_id", "R1"}}));
  EXPECT_EQ(status_of(r), QueryStatus::kBadRequest);
  r = ask(query("teleport"));
  EXPECT_EQ(status_of(r), QueryStatus::kBadRequest);
  EXPECT_NE(r.error().find("kind"), std::string::npos);
  EXPECT_TRUE(r.profiles().empty());
}

TEST_F(QueryHandlerTest, ResolveIsLeftToTheSolver) { EXPECT_FALSE(answer_query(*store_, query("resolve"))); }

TEST(SectionBbox, CoversTheSectionGeometryAndUnknownIsEmpty) {
  const auto net = generate_road_network({smooth_curved_road_spec("R1", {53.3, -6.22}, 90.0, 500.0)}).network;
  const auto b = section_bbox(net, "R1/fwd/0");
  ASSERT_TRUE(b);
  const auto p0 = point_at_chainage(net.roads()[0], 0.0), p1 = point_at_chainage(net.roads()[0], 100.0);
  for (const auto& p : {p0, p1}) {
    EXPECT_GE(p.lat_deg, b->min_lat_deg);
    EXPECT_LE(p.lat_deg, b->max_lat_deg);
    EXPECT_GE(p.lon_deg, b->min_lon_deg);
    EXPECT_LE(p.lon_deg, b->max_lon_deg);
  }
  // Heading east: 100 m is about 0.0015 degrees of longitude at 53.3 N.
  EXPECT_NEAR(b->max_lon_deg - b->min_lon_deg, 100.0 / (111320.0 * std::cos(53.3 * M_PI / 180)), 2e-5);
  EXPECT_FALSE(section_bbox(net, "R9/fwd/0"));
  EXPECT_FALSE(section_bbox(net, "garbage"));
}
