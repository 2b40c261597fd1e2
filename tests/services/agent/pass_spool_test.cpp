#include <gtest/gtest.h>

#include <unistd.h>

#include "roadfleet/scenario/scenario.h"
#include "roadfleet/sqlite/statement.h"
#include "roadfleet/services/pass_convert.h"
#include "roadfleet/vehicle_agent/pass_spool.h"

using namespace roadfleet;
using namespace roadfleet::services;
namespace fs = std::filesystem;

TEST(PassSpool, KeepsPassesUntilAckedAcrossReopen) {
  const fs::path file = fs::temp_directory_path() / ("rf_spool_" + std::to_string(::getpid()) + ".sqlite");
  fs::remove(file);
  const auto passes = load_source_passes(
      "simulate", "veh-02", fs::path(ROADFLEET_SOURCE_DIR) / "tests/services/e2e/small_scenario.yaml");
  ASSERT_EQ(passes.size(), 1u);
  Pass second = passes[0];
  second.start_utc = "2026-12-01T09:00:00Z";
  {
    PassSpool spool(file);
    EXPECT_TRUE(spool.add(passes[0]));
    EXPECT_FALSE(spool.add(passes[0]));  // same id
    EXPECT_TRUE(spool.add(second));
    EXPECT_EQ(spool.pending().size(), 2u);
  }
  {
    PassSpool spool(file);  // restart
    ASSERT_EQ(spool.pending().size(), 2u);
    const auto back = spool.load(dds_pass_id(passes[0]));
    ASSERT_TRUE(back);
    ASSERT_EQ(back->size(), passes[0].size());
    EXPECT_EQ(back->accel_z_mps2, passes[0].accel_z_mps2);
    EXPECT_EQ(back->fixes.size(), passes[0].fixes.size());
    EXPECT_TRUE(spool.acknowledge(dds_pass_id(passes[0]), true, ""));
    EXPECT_FALSE(spool.acknowledge(dds_pass_id(passes[0]), true, ""));
    EXPECT_TRUE(spool.acknowledge(dds_pass_id(second), false, "sample rate"));
  }
  PassSpool spool(file);
  EXPECT_TRUE(spool.pending().empty());
  EXPECT_FALSE(spool.add(passes[0]));  // acked passes are not spooled again
  EXPECT_FALSE(spool.load(dds_pass_id(passes[0])));
  const auto c = spool.counts();
  EXPECT_EQ(c.accepted, 1u);
  EXPECT_EQ(c.rejected, 1u);
  EXPECT_EQ(c.pending, 0u);
  fs::remove(file);
  fs::remove(fs::path(file.string() + "-wal"));
  fs::remove(fs::path(file.string() + "-shm"));
}

TEST(PassSpool, SourceFilteringByVehicle) {
  const auto sc = fs::path(ROADFLEET_SOURCE_DIR) / "tests/services/e2e/small_scenario.yaml";
  EXPECT_EQ(load_source_passes("simulate", "", sc).size(), 4u);
  EXPECT_TRUE(load_source_passes("simulate", "veh-99", sc).empty());
}

TEST(PassSpool, AdoptsASpoolFromBeforeTheSchemaWasVersioned) {
  const fs::path file = fs::temp_directory_path() / ("rf_spool_v0_" + std::to_string(::getpid()) + ".sqlite");
  fs::remove(file);
  {
    sqlite::Database raw(file);
    // The inline schema of the vehicle-agent before libs/sqlite (user_version 0).
    raw.exec(
        "CREATE TABLE spool(pass_id TEXT PRIMARY KEY, vehicle_id TEXT NOT NULL, state TEXT NOT NULL, "
        "reason TEXT NOT NULL DEFAULT '', added_unix_ns INTEGER NOT NULL, acked_unix_ns INTEGER, csv BLOB);"
        "INSERT INTO spool(pass_id, vehicle_id, state, added_unix_ns) VALUES('veh-01/1', 'veh-01', 'accepted', 1);");
  }
  {
    PassSpool spool(file);
    EXPECT_TRUE(spool.contains("veh-01/1"));
    EXPECT_EQ(spool.counts().accepted, 1u);
  }
  sqlite::Database check(file);
  EXPECT_EQ(sqlite::user_version(check), sqlite::latest_version(spool_migrations()));
  for (const char* ext : {"", "-wal", "-shm"}) fs::remove(file.string() + ext);
}
