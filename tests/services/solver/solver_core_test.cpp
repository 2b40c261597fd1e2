// fleet-solver core without DDS: validation, chunk reassembly, acks, persistence across
// a restart, resolve queries. Small simulated campaign: 500 m road, 4 half-cars, 500 Hz.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <mutex>

#include "roadfleet/fleet_solver/solver_core.h"
#include "roadfleet/fleet_solver/state_db.h"
#include "roadfleet/fleet_solver/worker_pool.h"
#include "roadfleet/pipeline/pipeline_config.h"
#include "roadfleet/pipeline/section_solver.h"
#include "roadfleet/scenario/scenario.h"
#include "roadfleet/services/pass_convert.h"
#include "roadfleet/sqlite/database.h"
#include "roadfleet/vehicle/reference_vehicles.h"

using namespace roadfleet;
using namespace roadfleet::services;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

const Scenario& scenario() {
  static const Scenario s = simulate_scenario(load_scenario_config(fs::path(ROADFLEET_SOURCE_DIR) /
                                                                   "tests/services/e2e/small_scenario.yaml"));
  return s;
}

// An operator's "solve this section again" (fleetctl resolve), correlation id c-1.
fleet::Query resolve_query(const std::string& section_id) {
  fleet::Query q;
  q.correlation_id("c-1");
  q.client_id("test");
  q.kind("resolve");
  fleet::Argument a;
  a.name("section_id");
  a.value(section_id);
  q.arguments({a});
  return q;
}

struct Recorder {
  std::mutex mu;
  std::vector<fleet::PassAck> acks;
  std::vector<fleet::SectionProfile> profiles;
  std::vector<fleet::VehicleCalibration> calibrations;
  std::vector<fleet::QueryReply> replies;
  SolverOutputs outputs() {
    SolverOutputs o;
    o.ack = [this](const fleet::PassAck& a) { std::lock_guard lk(mu); acks.push_back(a); };
    o.profile = [this](const fleet::SectionProfile& p) { std::lock_guard lk(mu); profiles.push_back(p); };
    o.calibration = [this](const fleet::VehicleCalibration& c) { std::lock_guard lk(mu); calibrations.push_back(c); };
    o.reply = [this](const fleet::QueryReply& r) { std::lock_guard lk(mu); replies.push_back(r); };
    return o;
  }
};

class SolverCoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("rf_solver_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::unique_ptr<SolverCore> make(Recorder& r, std::size_t max_section_passes = 0, std::size_t threads = 1,
                                   const std::vector<Vehicle>& known = {}, const std::string& db = "state.sqlite") {
    SolverSettings s;
    s.state_db = dir_ / db;
    s.max_section_passes = max_section_passes;
    // Long enough for every pass of a burst to be ingested (map matching and the
    // wheelbase estimate, up to ~1 s per pass on a loaded machine) before a section is due.
    s.debounce_s = 3.0;
    s.debounce_idle_s = 3.0;
    s.solve_threads = threads;
    PipelineConfig cfg = load_pipeline_config(fs::path(ROADFLEET_SOURCE_DIR) / "config/pipeline.yaml");
    return std::make_unique<SolverCore>(scenario().network.network, cfg, known, s, r.outputs());
  }
  // A first run that stores passes 0 and 1 (2 vehicles < min_distinct_vehicles 3: nothing solved) and stops.
  void store_first_two_passes() {
    Recorder rec;
    auto core = make(rec);
    for (std::size_t i = 0; i < 2; ++i) core->on_chunk(to_dds_chunks(scenario().passes[i], "t", 100000)[0]);
    ASSERT_TRUE(core->wait_idle(60s));
    ASSERT_EQ(rec.acks.size(), 2u);
    EXPECT_TRUE(rec.profiles.empty());
  }
  fs::path dir_;
};

}  // namespace

TEST_F(SolverCoreTest, RejectsInvalidPassesWithReasons) {
  Recorder rec;
  auto core = make(rec);
  Pass slow = scenario().passes[0];
  slow.start_utc = "2026-12-01T11:00:00Z";
  for (std::size_t i = 0; i < slow.t_s.size(); ++i) slow.t_s[i] = 0.02 * static_cast<double>(i);  // 50 Hz
  Pass few = scenario().passes[1];
  few.start_utc = "2026-12-01T12:00:00Z";
  few.fixes.resize(2);
  Pass wrong_model = scenario().passes[2];
  wrong_model.start_utc = "2026-12-01T13:00:00Z";
  fleet::Pass broken = to_dds_chunks(scenario().passes[3], "t", 100000)[0];
  broken.pass_id("broken");
  broken.model("unicycle");
  core->on_chunk(to_dds_chunks(slow, "t", 100000)[0]);
  core->on_chunk(to_dds_chunks(few, "t", 100000)[0]);
  core->on_chunk(broken);
  core->on_chunk(to_dds_chunks(scenario().passes[2], "t", 100000)[0]);  // accepted: veh-03 is half_car
  wrong_model.model = VehicleModel::sprung_mass;
  wrong_model.pitch_rate_radps.clear();
  core->on_chunk(to_dds_chunks(wrong_model, "t", 100000)[0]);
  ASSERT_TRUE(core->wait_idle(60s));
  ASSERT_EQ(rec.acks.size(), 5u);
  EXPECT_FALSE(rec.acks[0].accepted());
  EXPECT_NE(rec.acks[0].reason().find("sample rate"), std::string::npos) << rec.acks[0].reason();
  EXPECT_FALSE(rec.acks[1].accepted());
  EXPECT_NE(rec.acks[1].reason().find("fixes"), std::string::npos) << rec.acks[1].reason();
  EXPECT_FALSE(rec.acks[2].accepted());
  EXPECT_NE(rec.acks[2].reason().find("model"), std::string::npos) << rec.acks[2].reason();
  EXPECT_TRUE(rec.acks[3].accepted()) << rec.acks[3].reason();
  EXPECT_FALSE(rec.acks[4].accepted());
  EXPECT_NE(rec.acks[4].reason().find("known as half_car"), std::string::npos) << rec.acks[4].reason();
  const auto st = core->stats();
  EXPECT_EQ(st.passes_accepted, 1u);
  EXPECT_EQ(st.passes_rejected, 4u);
  EXPECT_TRUE(rec.profiles.empty());  // one vehicle: nothing solvable
}

TEST_F(SolverCoreTest, ChunkedPassesOutOfOrderAreSolvedOnce) {
  Recorder rec;
  auto core = make(rec);
  std::vector<fleet::Pass> all;
  for (const Pass& p : scenario().passes)
    for (auto& c : to_dds_chunks(p, "t", 4000)) all.push_back(std::move(c));
  ASSERT_GT(all.size(), 12u);  // ~15000 samples per pass -> 4 chunks each
  std::reverse(all.begin(), all.end());
  for (const auto& c : all) core->on_chunk(c);
  ASSERT_TRUE(core->wait_idle(60s));
  ASSERT_EQ(rec.acks.size(), 4u);
  for (const auto& a : rec.acks) EXPECT_TRUE(a.accepted()) << a.pass_id() << ": " << a.reason();
  // R1/fwd/1..3 fully covered by all four; the road-end sections 0 and 4 by the
  // calibrated vehicles that reach them, on what they cover (road_end_allowance_m).
  std::size_t inner = 0;
  for (const auto& p : rec.profiles) {
    EXPECT_EQ(p.revision(), 1u);
    EXPECT_GT(p.iri_m_per_km(), 2.0);
    EXPECT_LT(p.iri_m_per_km(), 8.0);
    if (p.section_id() == "R1/fwd/0" || p.section_id() == "R1/fwd/4") {
      EXPECT_GE(p.elevations_m().size(), 1701u);  // >= 85 m at 0.05 m
      EXPECT_LE(p.elevations_m().size(), 2001u);
      continue;
    }
    ++inner;
    EXPECT_EQ(p.n_vehicles(), 4u);
    EXPECT_EQ(p.elevations_m().size(), 2001u);  // 100 m at 0.05 m
  }
  EXPECT_EQ(inner, 3u);
  EXPECT_EQ(rec.calibrations.size() >= 4, true);
  EXPECT_EQ(core->stats().sections_solved, rec.profiles.size());
}

TEST_F(SolverCoreTest, StateSurvivesRestartAndResolveIncrementsRevision) {
  const auto& passes = scenario().passes;
  store_first_two_passes();
  Recorder rec;
  auto core = make(rec);
  EXPECT_EQ(core->stats().stored_passes, 2u);
  core->on_chunk(to_dds_chunks(passes[0], "t", 100000)[0]);  // resent after restart: re-acked, not re-added
  ASSERT_TRUE(core->wait_idle(60s));
  ASSERT_EQ(rec.acks.size(), 1u);
  EXPECT_TRUE(rec.acks[0].accepted());
  EXPECT_EQ(core->stats().passes_duplicate, 1u);
  core->on_chunk(to_dds_chunks(passes[2], "t", 100000)[0]);
  ASSERT_TRUE(core->wait_idle(60s));
  std::size_t inner = 0;
  for (const auto& p : rec.profiles)
    if (p.section_id() != "R1/fwd/0" && p.section_id() != "R1/fwd/4") {
      ++inner;
      EXPECT_EQ(p.n_vehicles(), 3u);
    }
  EXPECT_EQ(inner, 3u);

  fleet::Query q = resolve_query("R1/fwd/2");
  core->on_query(q);
  fleet::Query unknown = q;
  unknown.correlation_id("c-2");
  unknown.arguments()[0].value("R9/fwd/0");
  core->on_query(unknown);
  ASSERT_TRUE(core->wait_idle(60s));
  ASSERT_EQ(rec.replies.size(), 2u);
  const auto& ok = rec.replies[0].correlation_id() == "c-1" ? rec.replies[0] : rec.replies[1];
  const auto& bad = rec.replies[0].correlation_id() == "c-1" ? rec.replies[1] : rec.replies[0];
  EXPECT_EQ(status_of(ok), QueryStatus::kOk);
  ASSERT_EQ(ok.profiles().size(), 1u);
  EXPECT_EQ(ok.profiles()[0].section_id(), "R1/fwd/2");
  EXPECT_EQ(ok.profiles()[0].revision(), 2u);
  EXPECT_EQ(status_of(bad), QueryStatus::kNotFound);

  // A third start sees the revision and the calibrations.
  core.reset();
  Recorder rec3;
  auto core3 = make(rec3);
  core3->publish_calibrations();
  EXPECT_GE(rec3.calibrations.size(), 3u);
  core3->on_query(q);
  ASSERT_TRUE(core3->wait_idle(60s));
  ASSERT_EQ(rec3.replies.size(), 1u);
  ASSERT_EQ(rec3.replies[0].profiles().size(), 1u);
  EXPECT_EQ(rec3.replies[0].profiles()[0].revision(), 3u);
}

// Issue 9: a solver whose state DB is lost must not restart revisions at 1 (the store
// would ignore them as stale). It continues above what it sees on fleet/section_profiles,
// and solves again a section whose published revision the store already had.
TEST_F(SolverCoreTest, RevisionsContinueAboveTheStoresAfterTheStateDbIsLost) {
  const auto& passes = scenario().passes;
  std::vector<fleet::SectionProfile> first;
  {
    Recorder rec;
    auto core = make(rec);
    for (int i = 0; i < 3; ++i) core->on_chunk(to_dds_chunks(passes[i], "t", 100000)[0]);
    ASSERT_TRUE(core->wait_idle(180s));
    first = rec.profiles;
  }
  ASSERT_GE(first.size(), 3u);
  for (const char* ext : {"", "-wal", "-shm"}) fs::remove(dir_.string() + "/state.sqlite" + ext);

  Recorder rec;
  auto core = make(rec);
  EXPECT_EQ(core->stats().stored_passes, 0u);
  // The store's transient-local state: R1/fwd/2 at revision 7, R1/fwd/1 at revision 1.
  fleet::SectionProfile r2, r1;
  for (const auto& p : first) {
    if (p.section_id() == "R1/fwd/2") r2 = p;
    if (p.section_id() == "R1/fwd/1") r1 = p;
  }
  ASSERT_EQ(r2.section_id(), "R1/fwd/2");
  ASSERT_EQ(r1.section_id(), "R1/fwd/1");
  r2.revision(7);
  core->on_profile_seen(r2);
  core->on_profile_seen(r2);  // redelivery: nothing new
  EXPECT_EQ(core->stats().revisions_learned, 1u);
  for (int i = 0; i < 3; ++i) core->on_chunk(to_dds_chunks(passes[i], "t", 100000)[0]);
  ASSERT_TRUE(core->wait_idle(180s));
  std::map<std::string, std::uint32_t> latest;
  for (const auto& p : rec.profiles) latest[p.section_id()] = std::max(latest[p.section_id()], p.revision());
  EXPECT_EQ(latest.at("R1/fwd/2"), 8u);
  EXPECT_EQ(latest.at("R1/fwd/1"), 1u);  // nothing known of it: starts at 1

  // The store already had another revision 1 of R1/fwd/1 (the lost DB's): ours was
  // ignored, so the section is solved again as revision 2. Our own echo changes nothing.
  fleet::SectionProfile ours;
  for (const auto& p : rec.profiles)
    if (p.section_id() == "R1/fwd/3") ours = p;
  core->on_profile_seen(ours);
  const std::size_t before = rec.profiles.size();
  core->on_profile_seen(r1);
  ASSERT_TRUE(core->wait_idle(180s));
  EXPECT_EQ(core->stats().revision_conflicts, 1u);
  ASSERT_EQ(rec.profiles.size(), before + 1);
  EXPECT_EQ(rec.profiles.back().section_id(), "R1/fwd/1");
  EXPECT_EQ(rec.profiles.back().revision(), 2u);

  // The learned revision is kept in the state DB: a restart continues above it.
  core.reset();
  Recorder rec2;
  auto again = make(rec2);
  fleet::Query q = resolve_query("R1/fwd/2");
  again->on_query(q);
  ASSERT_TRUE(again->wait_idle(60s));
  ASSERT_EQ(rec2.replies.size(), 1u);
  ASSERT_EQ(rec2.replies[0].profiles().size(), 1u);
  EXPECT_EQ(rec2.replies[0].profiles()[0].revision(), 9u);
}

// D21: a solve uses at most max_section_passes passes, read from the state DB; a state
// file without stored segments (schema 1) has its passes segmented again on start.
TEST_F(SolverCoreTest, CapLimitsASolveAndAFileWithoutSegmentsIsSegmentedAgain) {
  const auto& passes = scenario().passes;
  {
    Recorder rec;
    auto core = make(rec, 3);
    for (const Pass& p : passes) core->on_chunk(to_dds_chunks(p, "t", 100000)[0]);
    ASSERT_TRUE(core->wait_idle(60s));
    ASSERT_EQ(rec.acks.size(), 4u);
    std::size_t inner = 0;
    for (const auto& p : rec.profiles)
      if (p.section_id() == "R1/fwd/2") {
        ++inner;
        EXPECT_EQ(p.n_passes(), 3u);  // of the 4 that cover it
        EXPECT_EQ(p.n_vehicles(), 3u);
      }
    EXPECT_GE(inner, 1u);
    EXPECT_GE(core->stats().segments_in_window, 12u);  // headers only: 4 passes x >= 3 sections
  }
  {
    sqlite::Database raw(dir_ / "state.sqlite");
    raw.exec("DELETE FROM pass_segments");
  }
  Recorder rec;
  auto core = make(rec);  // no cap
  EXPECT_EQ(core->stats().stored_passes, 4u);
  EXPECT_GE(core->stats().segments_in_window, 12u);
  fleet::Query q = resolve_query("R1/fwd/2");
  core->on_query(q);
  ASSERT_TRUE(core->wait_idle(60s));
  ASSERT_EQ(rec.replies.size(), 1u);
  ASSERT_EQ(rec.replies[0].profiles().size(), 1u) << rec.replies[0].error();
  EXPECT_EQ(rec.replies[0].profiles()[0].n_passes(), 4u);
  EXPECT_EQ(rec.replies[0].profiles()[0].n_vehicles(), 4u);
}

// A pass is acked once committed and map matched after (docs/decisions.md D29): one acked but not
// matched at a stop (no segment, no pass-section link) is matched on the next start and its
// sections become dirty; a resend is recognised from the stored body and only acked.
TEST_F(SolverCoreTest, AnAckedPassNotYetMatchedIsMatchedOnTheNextStart) {
  const auto& passes = scenario().passes;
  store_first_two_passes();
  std::size_t headers_before = 0;
  {
    sqlite::Database raw(dir_ / "state.sqlite");
    raw.exec("DELETE FROM pass_segments WHERE pass_id = '" + passes[1].pass_id() + "'");
    raw.exec("DELETE FROM pass_sections WHERE pass_id = '" + passes[1].pass_id() + "'");
    raw.exec("UPDATE sections SET dirty = 0");
  }
  Recorder rec;
  auto core = make(rec);
  EXPECT_GE(core->stats().segments_in_window, 6u);  // 2 passes x >= 3 sections
  headers_before = core->stats().segments_in_window;
  {
    SolverStateDb check(dir_ / "state.sqlite");
    EXPECT_TRUE(check.passes_without_segments().empty());
    std::size_t dirty = 0;
    for (const auto& s : check.sections()) dirty += s.dirty;
    EXPECT_GE(dirty, 3u);
  }
  fleet::Pass resent = to_dds_chunks(passes[1], "another agent instance", 100000)[0];
  core->on_chunk(resent);
  resent.accel_z_mps2()[3] += 0.5;
  core->on_chunk(resent);
  ASSERT_TRUE(core->wait_idle(60s));
  ASSERT_EQ(rec.acks.size(), 2u);
  EXPECT_TRUE(rec.acks[0].accepted());
  EXPECT_FALSE(rec.acks[1].accepted());
  EXPECT_NE(rec.acks[1].reason().find("reused"), std::string::npos) << rec.acks[1].reason();
  EXPECT_EQ(core->stats().passes_duplicate, 1u);
  EXPECT_EQ(core->stats().segments_in_window, headers_before);
}

// The worker pool (D25): with every vehicle calibrated (operator-known) no solve writes the
// book, so the sections are solved at the same time; each profile is bit for bit the
// one-thread profile. Without calibrations every section estimates the same vehicles:
// those are solved one after the other, in the one-thread order, with the same result.
TEST_F(SolverCoreTest, SectionsSolvedConcurrentlyGiveTheOneThreadResult) {
  const auto run = [&](std::size_t threads, const std::vector<Vehicle>& known, const std::string& db,
                       std::size_t& peak) {
    Recorder rec;
    auto core = make(rec, 0, threads, known, db);
    for (const Pass& p : scenario().passes) core->on_chunk(to_dds_chunks(p, "t", 100000)[0]);
    EXPECT_TRUE(core->wait_idle(180s));
    const SolverStats st = core->stats();
    peak = st.peak_solves_in_flight;
    if (!known.empty()) EXPECT_EQ(st.fast_path_solves, st.solves) << "every vehicle known: no search";
    std::map<std::string, fleet::SectionProfile> out;
    std::lock_guard lk(rec.mu);
    for (const auto& p : rec.profiles) out[p.section_id()] = p;
    return out;
  };
  for (const bool calibrated : {true, false}) {
    SCOPED_TRACE(calibrated ? "all vehicles known: fast path" : "no calibrations: consensus");
    const std::vector<Vehicle> known = calibrated ? scenario().vehicles : std::vector<Vehicle>{};
    std::size_t peak1 = 0, peak4 = 0;
    const auto one = run(1, known, calibrated ? "one_fast.sqlite" : "one.sqlite", peak1);
    const auto four = run(4, known, calibrated ? "four_fast.sqlite" : "four.sqlite", peak4);
    EXPECT_EQ(peak1, 1u);
    if (calibrated) EXPECT_GE(peak4, 2u) << "sections that share no uncalibrated vehicle are solved at once";
    // (uncalibrated: the first consensus sections one after the other; once calibrate_sections
    // of them calibrated every vehicle, the rest are fast-path solves and may overlap)
    ASSERT_GE(one.size(), 3u);
    ASSERT_EQ(one.size(), four.size());
    for (const auto& [sid, p] : one) {
      ASSERT_EQ(four.count(sid), 1u) << sid;
      const auto& q = four.at(sid);
      EXPECT_EQ(p.flags(), q.flags()) << sid;
      EXPECT_EQ(p.vehicle_ids(), q.vehicle_ids()) << sid;
      EXPECT_EQ(p.iri_low_m_per_km(), q.iri_low_m_per_km()) << sid;
      EXPECT_EQ(p.n_passes(), q.n_passes()) << sid;
      EXPECT_EQ(p.iri_m_per_km(), q.iri_m_per_km()) << sid;
      EXPECT_EQ(p.elevations_m(), q.elevations_m()) << sid;
    }
  }
}

// The fleet's wheelbase check (pipeline/fleet_wheelbase.h, D37) in the service: no pass
// estimate counts (min_distance_m beyond every pass), so every half-car is placed with a
// 6 m default against its true 4.75 m; the solves measure each against the others, correct
// it once two sections' lags agree, solve its other sections again (a correction beyond
// fleet_resolve_correction), confirm it from the measurements at it, and keep the
// corrections across a restart. fleetctl solve (solve_offline) corrects them before solving.
TEST_F(SolverCoreTest, WheelbasesTheFleetCorrectsArePlacedWithAndKeptAcrossARestart) {
  PipelineConfig cfg = load_pipeline_config(fs::path(ROADFLEET_SOURCE_DIR) / "config/pipeline.yaml");
  cfg.wheelbase_estimate.min_distance_m = 1e4;
  cfg.default_wheelbase_m = 6.0;
  const double truth = kTable1HalfCar.wheelbase_m();
  SolverSettings s;
  s.state_db = dir_ / "state.sqlite";
  s.debounce_s = s.debounce_idle_s = 3.0;
  {
    Recorder rec;
    SolverCore core(scenario().network.network, cfg, {}, s, rec.outputs());
    for (const Pass& p : scenario().passes) core.on_chunk(to_dds_chunks(p, "t", 100000)[0]);
    ASSERT_TRUE(core.wait_idle(180s));
    EXPECT_GE(core.stats().wheelbase_corrections, scenario().vehicles.size());
    std::lock_guard lk(rec.mu);
    EXPECT_FALSE(rec.profiles.empty());
  }
  {
    SolverStateDb db(s.state_db);
    const auto stored = db.vehicle_wheelbases();
    ASSERT_EQ(stored.size(), scenario().vehicles.size());
    for (const auto& w : stored) {
      EXPECT_LE(std::abs(w.wheelbase_m - truth), 0.05 * truth) << w.vehicle_id << " " << w.wheelbase_m;
      EXPECT_EQ(w.state, 2) << w.vehicle_id << ": confirmed (or put back) once measured at the correction";
      EXPECT_EQ(w.previous_m, 6.0) << w.vehicle_id;
    }
  }
  {
    Recorder rec;
    SolverCore again(scenario().network.network, cfg, {}, s, rec.outputs());
    ASSERT_TRUE(again.wait_idle(180s));
    EXPECT_EQ(again.stats().wheelbase_corrections, 0u) << "restored, not measured again from the default";
  }
  CalibrationBook book = make_calibration_book(cfg);
  const SolveReport offline = solve_offline(scenario().network.network, scenario().passes, cfg, book);
  ASSERT_EQ(offline.wheelbase_m.size(), scenario().vehicles.size());
  for (const auto& [v, w] : offline.wheelbase_m) EXPECT_LE(std::abs(w - truth), 0.05 * truth) << v << " " << w;
}

// The solver checks a given wheelbase against a pass's estimate (wheelbase.h) once per
// vehicle; later passes get the given value as the vehicle's estimate as well, which stops
// the estimate and leaves their segments bit for bit as they were.
TEST(GivenWheelbase, AlsoAsTheVehiclesEstimateItSegmentsThePassTheSame) {
  PipelineConfig given = load_pipeline_config(fs::path(ROADFLEET_SOURCE_DIR) / "config/pipeline.yaml");
  const Pass& pass = scenario().passes[0];
  given.known_wheelbase_m[pass.vehicle_id] = 4.3;
  PipelineConfig checked = given;
  checked.estimated_wheelbase_m[pass.vehicle_id] = 4.3;
  const NetworkProjector projector(scenario().network.network);
  const auto a = segment_pass(projector, pass, given), b = segment_pass(projector, pass, checked);
  ASSERT_FALSE(a.empty());
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].section_id, b[i].section_id);
    EXPECT_EQ(a[i].first_sample, b[i].first_sample);
    EXPECT_EQ(a[i].wheelbase_m, 4.3);
    EXPECT_EQ(a[i].wheelbase_m, b[i].wheelbase_m);
    EXPECT_EQ(a[i].accel_mps2, b[i].accel_mps2);
    EXPECT_EQ(a[i].pitch_rate_radps, b[i].pitch_rate_radps);
    EXPECT_EQ(a[i].front_chainage_m, b[i].front_chainage_m);
  }
}

TEST(WorkerPool, RunsEveryTaskOnceAndWaits) {
  WorkerPool pool(3);
  std::vector<int> hits(200, 0);
  std::vector<std::function<void()>> tasks;
  for (auto& h : hits) tasks.emplace_back([&h] { ++h; });
  pool.run_all(std::move(tasks));
  for (int h : hits) EXPECT_EQ(h, 1);
  pool.run_all({});  // nothing to do: returns
  WorkerPool none(0);
  int n = 0;
  none.run_all({[&] { ++n; }, [&] { ++n; }});
  EXPECT_EQ(n, 2);
}

TEST(SolverStats, HealthCountersNameEveryStatistic) {
  SolverStats s;
  s.passes_accepted = 3;
  s.solve_seconds_total = 1.5;
  s.queue_length = 2;
  s.heap_between_solves_bytes = 3 << 20;
  const auto h = s.health_counters();
  ASSERT_EQ(h.size(), 31u);
  const std::map<std::string, double> m(h.begin(), h.end());
  EXPECT_EQ(m.size(), 31u);  // distinct names
  EXPECT_EQ(m.at("heap_between_solves_mib"), 3.0);
  for (const char* hostile : {"chunks_oversized", "chunks_refused", "partial_passes_expired", "passes_conflicting",
                              "resolves_refused", "partial_bytes", "queued_bytes"})
    EXPECT_EQ(m.count(hostile), 1u) << hostile;
  EXPECT_EQ(m.at("passes_accepted"), 3.0);
  EXPECT_EQ(m.at("solve_seconds_total"), 1.5);
  EXPECT_EQ(m.at("queue_length"), 2.0);
  EXPECT_EQ(m.at("passes_rejected"), 0.0);
}
