// The fleet-solver's state file: versioned schema (services/fleet-solver/schema), rows
// round-trip, and files written before the schema was versioned are adopted as version 1.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "roadfleet/fleet_solver/state_db.h"
#include "roadfleet/sqlite/statement.h"

using namespace roadfleet;
using namespace roadfleet::services;
namespace fs = std::filesystem;

namespace {
class SolverStateDbTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("rf_state_db_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path file() const { return dir_ / "var" / "state.sqlite"; }
  fs::path dir_;
};
}  // namespace

TEST_F(SolverStateDbTest, RoundTripsPassesSectionsAndCalibrations) {
  {
    SolverStateDb db(file());  // creates var/
    PassSegment s0, s1;
    s0.pass_id = s1.pass_id = "veh-01/1";
    s0.vehicle_id = s1.vehicle_id = "veh-01";
    s0.section_id = "R1/fwd/0";
    s1.section_id = "R1/fwd/1";
    db.record_pass({"veh-01/1", "veh-01", "half_car", true, "", "csv text"}, 11, {s0, s1});
    db.record_pass({"veh-02/1", "veh-02", "half_car", false, "sample rate", "ignored"}, 12, {});
    db.record_solve({"R1/fwd/0", 3, false, "solved", 2.5, 4, 2, 99},
                    {{"veh-01", "half_car", {0.1, 1.0 / 3.0, 4e5}, 7, 1e-3, 2}});
  }
  SolverStateDb db(file());
  std::vector<SolverStateDb::StoredPass> passes;
  db.for_each_pass([&](const SolverStateDb::StoredPass& p) { passes.push_back(p); });
  ASSERT_EQ(passes.size(), 2u);
  const auto& accepted = passes[0].pass_id == "veh-01/1" ? passes[0] : passes[1];
  const auto& rejected = passes[0].pass_id == "veh-01/1" ? passes[1] : passes[0];
  EXPECT_TRUE(accepted.accepted);
  EXPECT_EQ(accepted.csv, "csv text");
  EXPECT_FALSE(rejected.accepted);
  EXPECT_EQ(rejected.reason, "sample rate");
  EXPECT_EQ(rejected.csv, "");  // a rejected pass keeps no data

  auto sections = db.sections();
  std::sort(sections.begin(), sections.end(),
            [](const auto& a, const auto& b) { return a.section_id < b.section_id; });
  ASSERT_EQ(sections.size(), 2u);
  EXPECT_EQ(sections[0].revision, 3u);
  EXPECT_FALSE(sections[0].dirty);  // solved
  EXPECT_TRUE(sections[1].dirty);   // has a pass, not solved yet

  const auto cals = db.calibrations();
  ASSERT_EQ(cals.size(), 1u);
  EXPECT_EQ(cals[0].parameters, (std::vector<double>{0.1, 1.0 / 3.0, 4e5}));  // exact
  EXPECT_EQ(cals[0].n_sections, 7u);
  EXPECT_EQ(cals[0].revision, 2u);
}

TEST_F(SolverStateDbTest, AdoptsAFileFromBeforeTheSchemaWasVersioned) {
  {
    sqlite::OpenOptions o;
    o.create_parent_directories = true;
    sqlite::Database raw(file(), o);
    // The inline schema of the fleet-solver before libs/sqlite (user_version 0).
    raw.exec(R"sql(
      CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT);
      CREATE TABLE passes(pass_id TEXT PRIMARY KEY, vehicle_id TEXT NOT NULL, model TEXT NOT NULL,
        accepted INTEGER NOT NULL, reason TEXT NOT NULL DEFAULT '', received_unix_ns INTEGER NOT NULL, csv BLOB);
      CREATE TABLE pass_sections(pass_id TEXT NOT NULL, section_id TEXT NOT NULL, PRIMARY KEY(pass_id, section_id));
      CREATE TABLE sections(section_id TEXT PRIMARY KEY, revision INTEGER NOT NULL DEFAULT 0,
        dirty INTEGER NOT NULL DEFAULT 0, status TEXT NOT NULL DEFAULT '', iri_m_per_km REAL,
        n_passes INTEGER NOT NULL DEFAULT 0, n_vehicles INTEGER NOT NULL DEFAULT 0,
        updated_unix_ns INTEGER NOT NULL DEFAULT 0);
      CREATE TABLE calibrations(vehicle_id TEXT PRIMARY KEY, model TEXT NOT NULL, parameters TEXT NOT NULL,
        n_sections INTEGER NOT NULL, objective REAL, revision INTEGER NOT NULL, updated_unix_ns INTEGER NOT NULL);
      INSERT INTO meta(key, value) VALUES('schema_version', '1');
      INSERT INTO sections(section_id, revision, dirty) VALUES('R1/rev/2', 5, 1);
    )sql");
    EXPECT_EQ(sqlite::user_version(raw), 0);
  }
  SolverStateDb db(file());
  const auto sections = db.sections();
  ASSERT_EQ(sections.size(), 1u);
  EXPECT_EQ(sections[0].revision, 5u);
  EXPECT_TRUE(sections[0].dirty);
  sqlite::Database check(file());
  EXPECT_EQ(sqlite::user_version(check), sqlite::latest_version(solver_state_migrations()));
}

TEST_F(SolverStateDbTest, SegmentsRoundTripExactlyAndHeadersComeWithoutSamples) {
  PassSegment a;
  a.pass_id = "veh-01@2026-01-01T10:00:00Z";
  a.vehicle_id = "veh-01";
  a.model = VehicleModel::half_car;
  a.section_id = "R1/fwd/1";
  a.dt_s = 0.002;
  a.first_sample = 1234;
  a.accel_mps2 = {0.1, -1.0 / 3.0, 2e-9};
  a.pitch_rate_radps = {1e-3, 2e-3, -3e-3};
  a.front_chainage_m = {100.0, 100.03, 100.06};
  a.forward = false;
  a.wheelbase_m = 4.75;
  a.max_speed_mps = 17.5;
  a.match_residual_rms_m = 0.4;
  PassSegment b = a;
  b.section_id = "R1/fwd/2";
  b.model = VehicleModel::sprung_mass;
  b.pitch_rate_radps.clear();
  {
    SolverStateDb db(file());
    db.record_pass({a.pass_id, "veh-01", "half_car", true, "", "csv"}, 11, {a, b});
  }
  SolverStateDb db(file());
  const auto got = db.load_segments("R1/fwd/1", {"nobody", a.pass_id});
  ASSERT_EQ(got.size(), 1u);  // the unknown pass is skipped
  const PassSegment& g = got[0];
  EXPECT_EQ(g.pass_id, a.pass_id);
  EXPECT_EQ(g.vehicle_id, a.vehicle_id);
  EXPECT_EQ(g.model, a.model);
  EXPECT_EQ(g.first_sample, a.first_sample);
  EXPECT_EQ(g.accel_mps2, a.accel_mps2);  // bit-exact
  EXPECT_EQ(g.pitch_rate_radps, a.pitch_rate_radps);
  EXPECT_EQ(g.front_chainage_m, a.front_chainage_m);
  EXPECT_EQ(g.forward, a.forward);
  EXPECT_EQ(g.dt_s, a.dt_s);
  EXPECT_EQ(g.wheelbase_m, a.wheelbase_m);
  EXPECT_EQ(g.max_speed_mps, a.max_speed_mps);
  EXPECT_EQ(g.match_residual_rms_m, a.match_residual_rms_m);
  const auto sm = db.load_segments("R1/fwd/2", {a.pass_id});
  ASSERT_EQ(sm.size(), 1u);
  EXPECT_EQ(sm[0].model, VehicleModel::sprung_mass);
  EXPECT_TRUE(sm[0].pitch_rate_radps.empty());
  std::vector<PassSegment> headers;
  db.for_each_segment_header([&](const PassSegment& s) { headers.push_back(s); });
  ASSERT_EQ(headers.size(), 2u);
  for (const auto& h : headers) {
    EXPECT_EQ(h.pass_id, a.pass_id);
    EXPECT_TRUE(h.accel_mps2.empty());
  }
  EXPECT_TRUE(db.passes_without_segments().empty());
  EXPECT_EQ(db.accepted_passes(), 1u);
  ASSERT_TRUE(db.find_pass(a.pass_id).has_value());
  EXPECT_EQ(db.find_pass(a.pass_id)->csv, "csv");
  EXPECT_FALSE(db.find_pass("nobody").has_value());
  EXPECT_EQ(db.vehicle_models(), (std::vector<std::pair<std::string, std::string>>{{"veh-01", "half_car"}}));
}

// Schema 3: a pass is committed (and acked) before it is map matched; its segments follow.
TEST_F(SolverStateDbTest, SegmentsFollowTheirPassInASecondTransaction) {
  SolverStateDb db(file());
  SolverStateDb::StoredPass a{"veh-01@1", "veh-01", "half_car", true, "", "", "body a"};
  SolverStateDb::StoredPass b{"veh-02@1", "veh-02", "half_car", true, "", "", "body b"};
  db.record_passes({{a, {}}, {b, {}}}, 5);
  EXPECT_EQ(db.find_pass(a.pass_id)->body, "body a");
  EXPECT_EQ(db.find_pass(a.pass_id)->csv, "");
  auto unmatched = db.passes_never_matched();
  std::sort(unmatched.begin(), unmatched.end());
  EXPECT_EQ(unmatched, (std::vector<std::string>{a.pass_id, b.pass_id}));
  EXPECT_TRUE(db.sections().empty());

  PassSegment s;
  s.pass_id = a.pass_id;
  s.vehicle_id = "veh-01";
  s.section_id = "R1/fwd/0";
  s.accel_mps2 = s.front_chainage_m = {1.0, 2.0};
  db.record_segments({s}, {b.pass_id});  // b covers no section
  EXPECT_TRUE(db.passes_without_segments().empty());
  EXPECT_TRUE(db.passes_never_matched().empty());
  ASSERT_EQ(db.sections().size(), 1u);
  EXPECT_TRUE(db.sections()[0].dirty);
  EXPECT_EQ(db.load_segments("R1/fwd/0", {a.pass_id}).size(), 1u);
}

TEST_F(SolverStateDbTest, ABlobOfTheWrongSizeIsRefused) {
  PassSegment a;
  a.pass_id = "p";
  a.vehicle_id = "v";
  a.section_id = "s";
  a.accel_mps2 = a.front_chainage_m = {1.0, 2.0};
  {
    SolverStateDb db(file());
    db.record_pass({"p", "v", "half_car", true, "", "csv"}, 1, {a});
  }
  {
    sqlite::Database raw(file());
    raw.exec("UPDATE pass_segments SET accel_mps2 = x'0102'");
  }
  SolverStateDb db(file());
  try {
    db.load_segments("s", {"p"});
    FAIL() << "no error";
  } catch (const sqlite::Error& e) {
    EXPECT_NE(std::string(e.what()).find("pass_segments.accel_mps2: 2 bytes, expected 2 samples x 8"),
              std::string::npos)
        << e.what();
  }
}

// The ingest's batch (D25): one transaction for all its passes; an error in any of them
// stores none (the batch is not acked, the agents resend it).
TEST_F(SolverStateDbTest, ABatchOfPassesIsStoredWholeOrNotAtAll) {
  SolverStateDb db(file());
  const auto seg = [](const std::string& pass, const std::string& section, std::size_t n) {
    PassSegment s;
    s.pass_id = pass;
    s.vehicle_id = pass.substr(0, 6);
    s.section_id = section;
    s.accel_mps2.assign(n, 0.5);
    s.front_chainage_m.assign(n, 1.0);
    return s;
  };
  std::vector<SolverStateDb::PassRecord> batch{
      {{"veh-01@1", "veh-01", "half_car", true, "", "a"}, {seg("veh-01@1", "R1/fwd/0", 10)}},
      {{"veh-02@1", "veh-02", "half_car", false, "sample rate", ""}, {}},
      {{"veh-03@1", "veh-03", "half_car", true, "", "c"}, {seg("veh-03@1", "R1/fwd/1", 10)}}};
  db.record_passes(batch, 5);
  EXPECT_EQ(db.accepted_passes(), 2u);
  ASSERT_TRUE(db.find_pass("veh-02@1"));
  EXPECT_EQ(db.sections().size(), 2u);

  auto bad = seg("veh-05@1", "R1/fwd/2", 10);
  bad.front_chainage_m.resize(3);  // arrays of different lengths: the insert throws
  std::vector<SolverStateDb::PassRecord> broken{
      {{"veh-04@1", "veh-04", "half_car", true, "", "d"}, {seg("veh-04@1", "R1/fwd/2", 10)}},
      {{"veh-05@1", "veh-05", "half_car", true, "", "e"}, {bad}}};
  EXPECT_ANY_THROW(db.record_passes(broken, 6));
  EXPECT_FALSE(db.find_pass("veh-04@1")) << "the first pass of the failed batch is not stored either";
  EXPECT_EQ(db.accepted_passes(), 2u);
  EXPECT_EQ(db.sections().size(), 2u);
}
