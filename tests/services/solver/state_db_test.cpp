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
    db.record_pass({"veh-01/1", "veh-01", "half_car", true, "", "csv text"}, 11, {"R1/fwd/0", "R1/fwd/1"});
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
