// ProfileStore: migrations, revisions (idempotent puts), every query, persistence, errors.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <fstream>

#include "roadfleet/store/profile_store.h"
#include "roadfleet/store/schema.h"

using namespace roadfleet;

namespace {

// A fresh temporary directory per test, removed afterwards.
class StoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("roadfleet_store_" + std::to_string(::getpid()) + "_" + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path db() const { return dir_ / "profiles.sqlite"; }
  std::filesystem::path dir_;
};

SectionProfileRecord make_section(const std::string& road, const std::string& dir, int index, std::uint32_t revision,
                                  double iri) {
  SectionProfileRecord r;
  r.road_id = road;
  r.direction = dir;
  r.section_id = road + "/" + dir + "/" + std::to_string(index);
  r.start_m = 100.0 * index;
  r.end_m = 100.0 * (index + 1);
  r.spacing_m = 0.25;
  for (int k = 0; k < 400; ++k) r.elevations_m.push_back(1e-3 * std::sin(0.05 * k + index) + 1e-6 * revision);
  r.pass_spread_m.assign(400, 2e-4 * (index + 1));
  r.pass_spread_rms_m = 1.5e-4;
  r.iri_m_per_km = iri;
  r.iso8608_class = iri < 2 ? "A" : "B";
  r.n_vehicles = 3 + revision;
  r.n_passes = 10 * revision;
  r.vehicle_ids = {"veh-01", "veh-02", "veh-03"};
  r.revision = revision;
  r.updated_unix_ns = 1'800'000'000'000'000'000LL + revision;
  r.iri_low_m_per_km = 0.9 * iri;
  r.iri_high_m_per_km = 1.15 * iri;
  if (index % 2) r.flags = {"few_vehicles"};
  // Box around a point moving north-east with the index.
  const double lat = 53.30 + 0.001 * index, lon = -6.22 + 0.001 * index + (road == "R2" ? 0.1 : 0.0);
  r.bbox = LatLonBox{lat, lon, lat + 0.0009, lon + 0.0009};
  return r;
}

VehicleCalibrationRecord make_calibration(const std::string& id, std::uint32_t revision) {
  VehicleCalibrationRecord c;
  c.vehicle_id = id;
  c.model = "sprung_mass";
  c.parameter_names = {"m_kg", "k_N_per_m"};
  c.parameters = {1000.0 + revision, 4.0e5 * revision};
  c.n_sections = 5 * revision;
  c.objective = 1.0 / revision;
  c.revision = revision;
  c.updated_unix_ns = 1'800'000'000'000'000'000LL + 7 * revision;
  return c;
}

std::vector<std::string> ids(const std::vector<SectionProfileRecord>& v) {
  std::vector<std::string> out;
  for (const auto& r : v) out.push_back(r.section_id);
  return out;
}

int raw_user_version(const std::filesystem::path& file) {
  sqlite3* db = nullptr;
  sqlite3_open(file.c_str(), &db);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, "PRAGMA user_version", -1, &st, nullptr);
  int v = -1;
  if (sqlite3_step(st) == SQLITE_ROW) v = sqlite3_column_int(st, 0);
  sqlite3_finalize(st);
  sqlite3_close(db);
  return v;
}

void raw_exec(const std::filesystem::path& file, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err);
  const std::string msg = err ? err : "";
  sqlite3_free(err);
  sqlite3_close(db);
  ASSERT_EQ(rc, SQLITE_OK) << msg;
}

}  // namespace

TEST(StoreSchema, MigrationsAreNumberedFromOneWithoutGaps) {
  const auto& m = schema_migrations();
  ASSERT_GE(m.size(), 2u);
  for (std::size_t i = 0; i < m.size(); ++i) {
    EXPECT_EQ(m[i].version, static_cast<int>(i + 1));
    EXPECT_FALSE(m[i].sql.empty());
  }
  EXPECT_EQ(m[0].file, "0001_initial.sql");
  EXPECT_EQ(ProfileStore::latest_schema_version(), static_cast<int>(m.size()));
}

TEST_F(StoreTest, CreatesFileWithLatestSchemaWalAndForeignKeys) {
  {
    ProfileStore s(db());
    EXPECT_EQ(s.schema_version(), ProfileStore::latest_schema_version());
    EXPECT_EQ(s.counts().sections, 0u);
    EXPECT_TRUE(s.sections().empty());
  }
  EXPECT_EQ(raw_user_version(db()), ProfileStore::latest_schema_version());
  // WAL is a persistent property of the file.
  sqlite3* raw = nullptr;
  sqlite3_open(db().c_str(), &raw);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(raw, "PRAGMA journal_mode", -1, &st, nullptr);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), "wal");
  sqlite3_finalize(st);
  sqlite3_close(raw);
}

TEST_F(StoreTest, MigratesVersionOneFileKeepingItsData) {
  {
    StoreOptions o;
    o.migrate_to_version = 1;
    ProfileStore s(db(), o);
    EXPECT_EQ(s.schema_version(), 1);
  }
  // A v1 file with one section in two revisions and one vehicle, written with v1 SQL.
  raw_exec(db(),
           "INSERT INTO section_revisions VALUES ('R1/fwd/0', 1, 'R1', 'fwd', 0, 100, 0.5, x'', x'', 0.1, 2.5, 'B', "
           "2, 4, 'veh-01\nveh-02', 11, 12);"
           "INSERT INTO section_revisions VALUES ('R1/fwd/0', 2, 'R1', 'fwd', 0, 100, 0.5, "
           "x'000000000000F03F0000000000000040', x'', 0.1, 3.5, 'C', 3, 6, 'veh-01\nveh-02\nveh-03', 21, 22);"
           "INSERT INTO sections VALUES ('R1/fwd/0', 2);"
           "INSERT INTO calibration_revisions VALUES ('veh-01', 1, 'sprung_mass', 'm_kg\nk_N_per_m', "
           "x'0000000000408F40', 3, 0.5, 31, 32);"
           "INSERT INTO vehicles VALUES ('veh-01', 1);");
  ProfileStore s(db());
  EXPECT_EQ(s.schema_version(), ProfileStore::latest_schema_version());
  const auto got = s.section("R1/fwd/0");
  ASSERT_TRUE(got);
  EXPECT_EQ(got->revision, 2u);
  EXPECT_EQ(got->elevations_m, (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(got->vehicle_ids, (std::vector<std::string>{"veh-01", "veh-02", "veh-03"}));
  EXPECT_FALSE(got->bbox);
  // Migration 3: revisions stored before the IRI interval have none (NaN) and no flags.
  EXPECT_TRUE(std::isnan(got->iri_low_m_per_km) && std::isnan(got->iri_high_m_per_km));
  EXPECT_TRUE(got->flags.empty());
  EXPECT_DOUBLE_EQ(got->pass_spread_rms_m, 0.1);
  // Migration 2 filled the query columns from the latest revision.
  EXPECT_EQ(ids(s.sections_by_road("R1")), std::vector<std::string>{"R1/fwd/0"});
  EXPECT_EQ(ids(s.sections_iri_above(3.0)), std::vector<std::string>{"R1/fwd/0"});
  EXPECT_TRUE(s.sections_iri_above(3.5).empty());
  EXPECT_EQ(s.history("R1/fwd/0").size(), 2u);
  const auto cal = s.calibration("veh-01");
  ASSERT_TRUE(cal);
  EXPECT_EQ(cal->parameters, std::vector<double>{1000.0});
  EXPECT_EQ(cal->parameter_names, (std::vector<std::string>{"m_kg", "k_N_per_m"}));
  EXPECT_TRUE(s.set_section_bbox("R1/fwd/0", {53.0, -6.3, 53.1, -6.2}));
  EXPECT_EQ(ids(s.sections_in_bbox({53.05, -6.25, 53.06, -6.24})), std::vector<std::string>{"R1/fwd/0"});
}

TEST_F(StoreTest, RoundTripsEveryFieldAndKeepsOnlyNewerRevisions) {
  ProfileStore s(db());
  const auto r1 = make_section("R1", "fwd", 0, 1, 1.5);
  EXPECT_TRUE(s.put_section(r1));
  EXPECT_EQ(s.section("R1/fwd/0"), r1);
  // The same revision again (DDS redelivery) and an older one are no-ops.
  EXPECT_FALSE(s.put_section(r1));
  auto r3 = make_section("R1", "fwd", 0, 3, 2.5);
  EXPECT_TRUE(s.put_section(r3));
  auto r2 = make_section("R1", "fwd", 0, 2, 9.0);
  EXPECT_FALSE(s.put_section(r2));
  EXPECT_EQ(s.section_revision("R1/fwd/0"), 3u);
  EXPECT_EQ(s.section("R1/fwd/0"), r3);
  const auto c = s.counts();
  EXPECT_EQ(c.sections, 1u);
  EXPECT_EQ(c.section_revisions, 2u);
  // History: every stored revision, oldest first, each with its own values.
  const auto h = s.history("R1/fwd/0");
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[0].revision, 1u);
  EXPECT_EQ(h[0].elevations_m, r1.elevations_m);
  EXPECT_DOUBLE_EQ(h[0].iri_m_per_km, 1.5);
  EXPECT_EQ(h[1], r3);
  EXPECT_TRUE(s.history("R9/fwd/0").empty());
  EXPECT_FALSE(s.section("R9/fwd/0"));
  EXPECT_FALSE(s.section_revision("R9/fwd/0"));
}

TEST_F(StoreTest, NewRevisionWithoutBoxKeepsTheStoredBox) {
  ProfileStore s(db());
  const auto r1 = make_section("R1", "fwd", 2, 1, 1.0);
  ASSERT_TRUE(s.put_section(r1));
  auto r2 = make_section("R1", "fwd", 2, 2, 1.1);
  r2.bbox.reset();
  ASSERT_TRUE(s.put_section(r2));
  EXPECT_EQ(s.section(r1.section_id)->bbox, r1.bbox);
  EXPECT_FALSE(s.set_section_bbox("R9/fwd/0", {0, 0, 1, 1}));
}

TEST_F(StoreTest, EmptyVectorsAndListsRoundTrip) {
  ProfileStore s(db());
  SectionProfileRecord r;
  r.section_id = "R1/rev/0";
  r.road_id = "R1";
  r.direction = "rev";
  r.revision = 0;
  ASSERT_TRUE(s.put_section(r));
  EXPECT_EQ(s.section("R1/rev/0"), r);
  EXPECT_THROW(s.put_section(SectionProfileRecord{}), std::invalid_argument);
}

TEST_F(StoreTest, QueriesByRoadBoxIriAndAll) {
  ProfileStore s(db());
  // R1 fwd 0..11 (more than 10: Fast DDS's default instance limit is no concern here),
  // R1 rev 0, R2 fwd 0..2; IRI = 1 + 0.5 * index.
  for (int i = 11; i >= 0; --i) ASSERT_TRUE(s.put_section(make_section("R1", "fwd", i, 1, 1.0 + 0.5 * i)));
  ASSERT_TRUE(s.put_section(make_section("R1", "rev", 0, 1, 4.0)));
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(s.put_section(make_section("R2", "fwd", i, 1, 1.0 + 0.5 * i)));

  const auto all = s.sections();
  ASSERT_EQ(all.size(), 16u);
  // Ordered by road, direction, chainage (not by id text: 10 after 9).
  EXPECT_EQ(all[0].section_id, "R1/fwd/0");
  EXPECT_EQ(all[10].section_id, "R1/fwd/10");
  EXPECT_EQ(all[12].section_id, "R1/rev/0");
  EXPECT_EQ(all[13].section_id, "R2/fwd/0");

  EXPECT_EQ(s.sections_by_road("R2").size(), 3u);
  EXPECT_EQ(s.sections_by_road("R1").size(), 13u);
  EXPECT_TRUE(s.sections_by_road("R3").empty());

  // IRI strictly above 5.0: R1/fwd/9 (5.5), 10 (6.0), 11 (6.5); 8 is exactly 5.0.
  EXPECT_EQ(ids(s.sections_iri_above(5.0)), (std::vector<std::string>{"R1/fwd/9", "R1/fwd/10", "R1/fwd/11"}));
  EXPECT_EQ(s.sections_iri_above(0.0).size(), 16u);

  // Box over R1 sections 3..5 (index i box: lat 53.30 + 0.001 i .. + 0.0009).
  const LatLonBox q{53.3032, -6.2168, 53.3051, -6.2149};
  EXPECT_EQ(ids(s.sections_in_bbox(q)), (std::vector<std::string>{"R1/fwd/3", "R1/fwd/4", "R1/fwd/5"}));
  // R2 is 0.1 degrees east: a box around it finds only R2 sections.
  const auto r2 = s.sections_in_bbox({53.2, -6.13, 53.4, -6.0});
  EXPECT_EQ(ids(r2), (std::vector<std::string>{"R2/fwd/0", "R2/fwd/1", "R2/fwd/2"}));
  EXPECT_TRUE(s.sections_in_bbox({10, 10, 11, 11}).empty());
  // Consistent with LatLonBox::intersects.
  for (const auto& r : all) {
    const bool in = r.bbox->intersects(q);
    const auto hits = ids(s.sections_in_bbox(q));
    EXPECT_EQ(in, std::find(hits.begin(), hits.end(), r.section_id) != hits.end()) << r.section_id;
  }
}

TEST_F(StoreTest, CalibrationsLatestHistoryAndIdempotency) {
  ProfileStore s(db());
  EXPECT_TRUE(s.put_calibration(make_calibration("veh-02", 1)));
  EXPECT_TRUE(s.put_calibration(make_calibration("veh-01", 1)));
  EXPECT_TRUE(s.put_calibration(make_calibration("veh-01", 4)));
  EXPECT_FALSE(s.put_calibration(make_calibration("veh-01", 4)));
  EXPECT_FALSE(s.put_calibration(make_calibration("veh-01", 2)));
  const auto all = s.calibrations();
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0], make_calibration("veh-01", 4));
  EXPECT_EQ(all[1], make_calibration("veh-02", 1));
  EXPECT_EQ(s.calibration("veh-02"), make_calibration("veh-02", 1));
  EXPECT_FALSE(s.calibration("veh-09"));
  const auto h = s.calibration_history("veh-01");
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[0].revision, 1u);
  EXPECT_EQ(h[1].revision, 4u);
  EXPECT_EQ(s.counts().vehicles, 2u);
  EXPECT_EQ(s.counts().calibration_revisions, 3u);
}

TEST_F(StoreTest, ReopeningKeepsEverything) {
  std::vector<SectionProfileRecord> written;
  {
    ProfileStore s(db());
    for (int i = 0; i < 5; ++i) {
      written.push_back(make_section("R1", "fwd", i, 2, 1.0 + i));
      ASSERT_TRUE(s.put_section(make_section("R1", "fwd", i, 1, 0.5)));
      ASSERT_TRUE(s.put_section(written.back()));
    }
    ASSERT_TRUE(s.put_calibration(make_calibration("veh-01", 3)));
  }
  ProfileStore s(db());
  EXPECT_EQ(s.sections(), written);
  EXPECT_EQ(s.history("R1/fwd/4").size(), 2u);
  EXPECT_EQ(s.calibration("veh-01"), make_calibration("veh-01", 3));
  EXPECT_FALSE(s.put_section(written[0]));  // still idempotent after reopening
  // Read-only opening sees the same state.
  StoreOptions ro;
  ro.read_only = true;
  ProfileStore r(db(), ro);
  EXPECT_EQ(r.sections().size(), 5u);
}

TEST_F(StoreTest, NewerSchemaIsAClearError) {
  { ProfileStore s(db()); }
  raw_exec(db(), "PRAGMA user_version = 99");
  try {
    ProfileStore s(db());
    FAIL() << "expected StoreError";
  } catch (const StoreError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(db().string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("schema version 99 is newer"), std::string::npos) << msg;
  }
}

TEST_F(StoreTest, CorruptFileIsAClearError) {
  {
    std::ofstream f(db(), std::ios::binary);
    for (int i = 0; i < 300; ++i) f << "this is not a SQLite database, just text. ";
  }
  try {
    ProfileStore s(db());
    FAIL() << "expected StoreError";
  } catch (const StoreError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(db().string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("not a roadfleet profile store"), std::string::npos) << msg;
  }
}

TEST_F(StoreTest, MissingDirectoryIsAClearError) {
  EXPECT_THROW(ProfileStore(dir_ / "no" / "such" / "dir" / "x.sqlite"), StoreError);
}

TEST_F(StoreTest, ReadOnlyOldSchemaIsAClearError) {
  {
    StoreOptions o;
    o.migrate_to_version = 1;
    ProfileStore s(db(), o);
  }
  StoreOptions ro;
  ro.read_only = true;
  EXPECT_THROW(ProfileStore(db(), ro), StoreError);
}
