// The profile store's ingest queue without DDS: newer revisions stored and republished,
// redeliveries ignored, invalid samples and failed writes counted, queries answered,
// stored state republished and boxed from the road network.
#include <gtest/gtest.h>
#include <unistd.h>

#include "roadfleet/profile_store/query_handler.h"
#include "roadfleet/profile_store/store_core.h"
#include "roadfleet/services/query_protocol.h"

using namespace roadfleet;
using namespace roadfleet::profile_store;
using namespace std::chrono_literals;
using services::QueryStatus;

namespace {

const RoadNetwork& network() {  // R1: 500 m, 5 sections per direction
  static const RoadNetwork n =
      generate_road_network({smooth_curved_road_spec("R1", {53.3, -6.22}, 45.0, 500.0)}).network;
  return n;
}

fleet::SectionProfile profile(const std::string& section_id, std::uint32_t revision, double iri) {
  fleet::SectionProfile s;
  s.section_id(section_id);
  s.road_id("R1");
  s.direction("fwd");
  s.start_m(100.0);
  s.end_m(200.0);
  s.spacing_m(1.0);
  s.elevations_m(std::vector<double>(100, 1e-3));
  s.iri_m_per_km(iri);
  s.iso8608_class("A");
  s.revision(revision);
  return s;
}

fleet::VehicleCalibration calibration(std::uint32_t revision) {
  fleet::VehicleCalibration c;
  c.vehicle_id("veh-01");
  c.model("sprung_mass");
  c.parameter_names({"m_kg", "k_N_per_m"});
  c.parameters({1000.0, 4e5});
  c.revision(revision);
  return c;
}

class StoreCoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    file_ = std::filesystem::temp_directory_path() /
            ("roadfleet_store_core_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".sqlite");
    remove_files();
    store_ = std::make_unique<ProfileStore>(file_);
  }
  void TearDown() override {
    store_.reset();
    remove_files();
  }
  void remove_files() {
    for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(file_.string() + ext);
  }
  StoreOutputs outputs() {
    return {[this](const fleet::SectionProfile& s) { profiles_.push_back(s); return writes_ok_; },
            [this](const fleet::VehicleCalibration& c) { calibrations_.push_back(c); return writes_ok_; },
            [this](const fleet::QueryReply& r) { replies_.push_back(r); return writes_ok_; }};
  }
  /// Handles everything queued (each push is handled by exactly one process_next).
  void drain(StoreCore& core, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) ASSERT_TRUE(core.process_next(1s));
    EXPECT_FALSE(core.process_next(0ms));
  }
  std::filesystem::path file_;
  std::unique_ptr<ProfileStore> store_;
  std::vector<fleet::SectionProfile> profiles_;
  std::vector<fleet::VehicleCalibration> calibrations_;
  std::vector<fleet::QueryReply> replies_;
  bool writes_ok_ = true;
};

}  // namespace

TEST_F(StoreCoreTest, StoresAndRepublishesOnlyNewerRevisions) {
  StoreCore core(*store_, network(), "store-test", outputs());
  EXPECT_FALSE(core.process_next(0ms));
  core.push(profile("R1/fwd/1", 1, 2.0));
  core.push(profile("R1/fwd/1", 1, 2.0));  // redelivery
  core.push(profile("R1/fwd/1", 2, 2.5));
  core.push(profile("R1/fwd/1", 1, 9.0));  // older than stored
  core.push(calibration(1));
  core.push(calibration(1));
  drain(core, 6);
  ASSERT_EQ(profiles_.size(), 2u);
  EXPECT_EQ(profiles_[1].revision(), 2u);
  EXPECT_EQ(calibrations_.size(), 1u);
  const auto stored = store_->section("R1/fwd/1");
  ASSERT_TRUE(stored);
  EXPECT_EQ(stored->revision, 2u);
  EXPECT_DOUBLE_EQ(stored->iri_m_per_km, 2.5);
  ASSERT_TRUE(stored->bbox);  // from the road network
  const auto c = core.counters();
  EXPECT_EQ(c.stored.sections, 1u);
  EXPECT_EQ(c.stored.section_revisions, 2u);
  EXPECT_EQ(c.stored.vehicles, 1u);
  EXPECT_EQ(c.samples_ignored, 3u);
  EXPECT_EQ(c.errors, 0u);
  const auto h = c.health_counters();
  ASSERT_EQ(h.size(), 12u);
  EXPECT_EQ(h[0], (std::pair<std::string, double>{"profiles_stored", 1.0}));
  EXPECT_EQ(h[7], (std::pair<std::string, double>{"samples_ignored", 3.0}));
  EXPECT_EQ(h[11], (std::pair<std::string, double>{"samples_rejected", 0.0}));
}

TEST_F(StoreCoreTest, InvalidSamplesAndFailedWritesAreCountedNotFatal) {
  StoreCore core(*store_, std::nullopt, "store-test", outputs());
  auto bad = profile("R1/fwd/1", 1, 2.0);
  bad.direction("up");
  core.push(bad);
  auto bad_cal = calibration(1);
  bad_cal.parameters({1.0});
  core.push(bad_cal);
  writes_ok_ = false;
  core.push(profile("R1/fwd/2", 1, 2.0));  // stored, republication fails
  drain(core, 3);
  EXPECT_EQ(core.counters().errors, 3u);
  EXPECT_EQ(core.counters().samples_rejected, 2u);  // the failed write is an error, not a rejection
  EXPECT_EQ(core.counters().stored.sections, 1u);
  EXPECT_FALSE(store_->section("R1/fwd/2")->bbox);  // no network
}

// Hostile senders: samples beyond StoreLimits or off the road network are rejected, a
// reply above max_reply_bytes is refused as a bad request naming its size.
TEST_F(StoreCoreTest, LimitsRejectOversizedSamplesAndReplies) {
  StoreLimits lim;
  lim.max_profile_samples = 100;
  lim.max_parameters = 4;
  lim.max_reply_bytes = 1000;
  StoreCore core(*store_, network(), "store-test", outputs(), lim);
  core.push(profile("R1/fwd/1", 1, 2.0));  // 100 samples: within the limit, stored
  auto big = profile("R1/fwd/2", 1, 2.0);
  big.elevations_m(std::vector<double>(101, 0.0));
  big.pass_spread_m({});
  core.push(big);
  core.push(profile("R7/fwd/0", 1, 2.0));  // not in the network
  auto cal = calibration(1);
  cal.parameter_names({"a", "b", "c", "d", "e"});
  cal.parameters({1, 2, 3, 4, 5});
  core.push(cal);
  drain(core, 4);
  const auto c = core.counters();
  EXPECT_EQ(c.samples_rejected, 3u);
  EXPECT_EQ(c.stored.sections, 1u);
  EXPECT_FALSE(store_->section("R1/fwd/2"));
  EXPECT_FALSE(store_->section("R7/fwd/0"));
  EXPECT_EQ(check_limits(big, lim, &network()), "elevations_m: 101, at most 100 (profile_store.max_profile_samples)");
  // `sections`: the stored profile alone is more than 1000 bytes (800 of elevations).
  const auto reply = answer_query(*store_, services::make_query("c", "q-1", "sections", {}), lim.max_reply_bytes);
  ASSERT_TRUE(reply);
  EXPECT_EQ(reply->status(), 1);
  EXPECT_NE(reply->error().find("above profile_store.max_reply_bytes 1000"), std::string::npos) << reply->error();
  EXPECT_TRUE(reply->profiles().empty());
  const auto ok = answer_query(*store_, services::make_query("c", "q-2", "sections", {}));  // default limit
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status(), 0);
  EXPECT_EQ(ok->profiles().size(), 1u);
}

TEST_F(StoreCoreTest, AnswersTheStoresQueriesOnly) {
  StoreCore core(*store_, std::nullopt, "store-test", outputs());
  core.push(profile("R1/fwd/1", 1, 2.0));
  core.push(services::make_query("c", "q-1", services::query_kind::kSection, {{"section_id", "R1/fwd/1"}}));
  core.push(services::make_query("c", "q-2", services::query_kind::kSection, {{"sectionid", "R1/fwd/1"}}));
  core.push(services::make_query("c", "q-3", services::query_kind::kResolve, {{"section_id", "R1/fwd/1"}}));
  drain(core, 4);
  ASSERT_EQ(replies_.size(), 2u);  // resolve is the solver's
  EXPECT_EQ(replies_[0].correlation_id(), "q-1");
  EXPECT_EQ(services::status_of(replies_[0]), QueryStatus::kOk);
  ASSERT_EQ(replies_[0].profiles().size(), 1u);
  EXPECT_EQ(services::status_of(replies_[1]), QueryStatus::kBadRequest);
  EXPECT_EQ(core.counters().queries_answered, 2u);
  EXPECT_EQ(core.counters().bad_queries, 1u);
}

TEST_F(StoreCoreTest, RepublishesStoredStateAndBoxesSectionsStoredWithoutOne) {
  {
    StoreCore before(*store_, std::nullopt, "store-test", outputs());
    before.push(profile("R1/fwd/1", 3, 2.0));
    before.push(profile("R9/fwd/0", 1, 2.0));  // not in the network
    before.push(calibration(2));
    drain(before, 3);
  }
  ASSERT_FALSE(store_->section("R1/fwd/1")->bbox);
  profiles_.clear();
  calibrations_.clear();
  StoreCore core(*store_, network(), "store-test", outputs());
  core.fill_missing_bboxes();
  EXPECT_TRUE(store_->section("R1/fwd/1")->bbox);
  EXPECT_FALSE(store_->section("R9/fwd/0")->bbox);
  EXPECT_EQ(core.republish(), 3u);
  ASSERT_EQ(profiles_.size(), 2u);
  EXPECT_EQ(calibrations_.size(), 1u);
  EXPECT_EQ(calibrations_[0].revision(), 2u);
  EXPECT_EQ(core.counters().republished, 3u);
  EXPECT_EQ(core.counters().stored.sections, 2u);
}
