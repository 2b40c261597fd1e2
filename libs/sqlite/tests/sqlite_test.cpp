// libs/sqlite: connection set-up, statements, transactions, versioned migrations.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "roadfleet/sqlite/database.h"
#include "roadfleet/sqlite/migrations.h"
#include "roadfleet/sqlite/statement.h"
#include "roadfleet/sqlite/transaction.h"

using namespace roadfleet::sqlite;

namespace {

class SqliteTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("roadfleet_sqlite_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path file() const { return dir_ / "test.sqlite"; }
  std::filesystem::path dir_;
};

std::int64_t count(Database& db, const std::string& table) {
  Statement q(db, "SELECT count(*) FROM " + table);
  return q.step() ? q.int64(0) : -1;
}

bool has_table(Database& db, const std::string& table) {
  Statement q(db, "SELECT 1 FROM sqlite_master WHERE type='table' AND name=?1");
  q.bind(1, table);
  return q.step();
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

const std::vector<Migration> kTwoVersions{
    {1, "0001_initial.sql", "CREATE TABLE passes(pass_id TEXT PRIMARY KEY, n INTEGER NOT NULL);"},
    {2, "0002_reason.sql", "ALTER TABLE passes ADD COLUMN reason TEXT NOT NULL DEFAULT '';\n"
                           "CREATE TABLE acks(pass_id TEXT PRIMARY KEY);"},
};

}  // namespace

TEST_F(SqliteTest, OpensReadWriteInWalModeCreatingDirectoriesWhenAsked) {
  OpenOptions o;
  o.create_parent_directories = true;
  const auto nested = dir_ / "a" / "b" / "state.sqlite";
  Database db(nested, o);
  EXPECT_TRUE(std::filesystem::exists(nested));
  Statement mode(db, "PRAGMA journal_mode");
  ASSERT_TRUE(mode.step());
  EXPECT_EQ(mode.text(0), "wal");
  Statement sync(db, "PRAGMA synchronous");
  ASSERT_TRUE(sync.step());
  EXPECT_EQ(sync.int64(0), 1);  // NORMAL
}

TEST_F(SqliteTest, MissingDirectoryAndNonDatabaseFilesAreClearErrors) {
  OpenOptions o;
  o.kind = "roadfleet spool";
  const auto missing = dir_ / "no" / "such" / "x.sqlite";
  const std::string m1 = message_of([&] { Database db(missing, o); });
  EXPECT_EQ(m1.rfind(missing.string() + ": cannot open roadfleet spool: ", 0), 0u) << m1;

  {
    std::ofstream f(file(), std::ios::binary);
    for (int i = 0; i < 300; ++i) f << "this is not a SQLite database, just text. ";
  }
  const std::string m2 = message_of([&] { Database db(file(), o); });
  EXPECT_EQ(m2.rfind(file().string() + ": not a roadfleet spool (SQLite: ", 0), 0u) << m2;
  EXPECT_THROW(Database(file(), o), Error);
}

TEST_F(SqliteTest, StatementsBindAndReadEveryType) {
  Database db(file());
  db.exec("CREATE TABLE t(i INTEGER, r REAL, s TEXT, b BLOB, n TEXT)");
  const std::string bytes("\x00\x01\xff", 3);
  Statement ins(db, "INSERT INTO t VALUES(?1, ?2, ?3, ?4, ?5)");
  ins.bind(1, std::int64_t{1} << 40).bind(2, 0.1).bind(3, std::string_view{}).bind_blob(4, bytes).bind_null(5).run();
  EXPECT_EQ(db.changes(), 1);
  ins.reset();
  ins.bind(1, 7).bind(2, -2.5).bind(3, "x").bind_blob(4, nullptr, 0).bind(5, std::string("y")).run();

  Statement q(db, "SELECT i, r, s, b, n, s IS NULL, b IS NULL FROM t ORDER BY rowid");
  ASSERT_TRUE(q.step());
  EXPECT_EQ(q.int64(0), std::int64_t{1} << 40);
  EXPECT_EQ(q.real(1), 0.1);
  EXPECT_EQ(q.text(2), "");
  EXPECT_EQ(q.int64(5), 0);  // an empty view is '' , not NULL
  EXPECT_EQ(q.blob(3), bytes);
  EXPECT_TRUE(q.is_null(4));
  ASSERT_TRUE(q.step());
  EXPECT_EQ(q.int64(0), 7);
  EXPECT_EQ(q.text(2), "x");
  EXPECT_EQ(q.blob(3), "");
  EXPECT_EQ(q.int64(6), 0);  // a zero-length blob is not NULL
  EXPECT_EQ(q.text(4), "y");
  EXPECT_FALSE(q.step());
}

TEST_F(SqliteTest, FailedStatementsNameTheFile) {
  Database db(file());
  const std::string m = message_of([&] { Statement q(db, "SELECT * FROM nowhere"); });
  EXPECT_EQ(m.rfind(file().string() + ": SQLite prepare failed", 0), 0u) << m;
  EXPECT_NE(m.find("no such table: nowhere"), std::string::npos) << m;
  db.exec("CREATE TABLE u(k TEXT PRIMARY KEY)");
  Statement ins(db, "INSERT INTO u VALUES('a')");
  ins.run();
  ins.reset();
  const std::string m2 = message_of([&] { ins.run(); });
  EXPECT_NE(m2.find("UNIQUE constraint failed"), std::string::npos) << m2;
}

TEST_F(SqliteTest, TransactionRollsBackUnlessCommitted) {
  Database db(file());
  db.exec("CREATE TABLE t(x INTEGER)");
  {
    Transaction tx(db);
    db.exec("INSERT INTO t VALUES(1)");
  }
  EXPECT_EQ(count(db, "t"), 0);
  try {
    Transaction tx(db);
    db.exec("INSERT INTO t VALUES(2)");
    throw std::runtime_error("failure between the writes");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(count(db, "t"), 0);
  {
    Transaction tx(db);
    db.exec("INSERT INTO t VALUES(3)");
    tx.commit();
  }
  EXPECT_EQ(count(db, "t"), 1);
}

TEST_F(SqliteTest, MigratesAnEmptyFileToTheLatestVersion) {
  EXPECT_EQ(latest_version(kTwoVersions), 2);
  Database db(file());
  EXPECT_EQ(user_version(db), 0);
  EXPECT_EQ(migrate(db, kTwoVersions), 2);
  EXPECT_EQ(user_version(db), 2);
  EXPECT_TRUE(has_table(db, "passes"));
  EXPECT_TRUE(has_table(db, "acks"));
  db.exec("INSERT INTO passes(pass_id, n) VALUES('p1', 3)");
  Statement q(db, "SELECT reason FROM passes");
  ASSERT_TRUE(q.step());
  EXPECT_EQ(q.text(0), "");
}

TEST_F(SqliteTest, ReopeningAtTheSameVersionAppliesNothingAndKeepsTheData) {
  {
    Database db(file());
    migrate(db, kTwoVersions);
    db.exec("INSERT INTO passes(pass_id, n) VALUES('p1', 3)");
  }
  Database db(file());
  // Migration 1 is a plain CREATE TABLE: running it again would fail.
  EXPECT_EQ(migrate(db, kTwoVersions), 2);
  EXPECT_EQ(user_version(db), 2);
  EXPECT_EQ(count(db, "passes"), 1);
  EXPECT_NO_THROW(require_latest(db, kTwoVersions));
}

TEST_F(SqliteTest, MigratesAnOlderFileStepByStep) {
  {
    Database db(file());
    EXPECT_EQ(migrate(db, kTwoVersions, 1), 1);
    EXPECT_FALSE(has_table(db, "acks"));
    db.exec("INSERT INTO passes(pass_id, n) VALUES('p1', 3)");
    EXPECT_THROW(require_latest(db, kTwoVersions), SchemaError);
  }
  Database db(file());
  EXPECT_EQ(migrate(db, kTwoVersions), 2);
  Statement q(db, "SELECT pass_id, n, reason FROM passes");
  ASSERT_TRUE(q.step());
  EXPECT_EQ(q.text(0), "p1");
  EXPECT_EQ(q.int64(1), 3);
  EXPECT_TRUE(has_table(db, "acks"));
}

TEST_F(SqliteTest, RefusesAFileNewerThanItsMigrations) {
  {
    Database db(file());
    migrate(db, kTwoVersions);
    db.exec("PRAGMA user_version=7");
  }
  Database db(file());
  const std::vector<Migration> older(kTwoVersions.begin(), kTwoVersions.begin() + 1);
  const std::string m = message_of([&] { migrate(db, older); });
  EXPECT_EQ(m, file().string() + ": schema version 7 is newer than this program knows (1); use a newer roadfleet build");
  EXPECT_THROW(migrate(db, kTwoVersions), SchemaError);
  EXPECT_THROW(require_latest(db, kTwoVersions), SchemaError);
  EXPECT_EQ(user_version(db), 7);  // untouched
}

TEST_F(SqliteTest, AFailedMigrationRollsBackToThePreviousVersion) {
  const std::vector<Migration> broken{
      kTwoVersions[0],
      {2, "0002_broken.sql", "CREATE TABLE acks(pass_id TEXT PRIMARY KEY);\n"
                             "ALTER TABLE passes ADD COLUMN reason TEXT;\n"
                             "ALTER TABLE no_such_table ADD COLUMN x INTEGER;"},
  };
  OpenOptions o;
  o.kind = "solver state file";
  Database db(file(), o);
  SchemaError error("");
  try {
    migrate(db, broken);
    FAIL() << "expected SchemaError";
  } catch (const SchemaError& e) {
    error = e;
  }
  const std::string m = error.what();
  EXPECT_EQ(m.rfind(file().string() + ": migration 0002_broken.sql failed, the solver state file stays at schema "
                                      "version 1: no such table: no_such_table",
                    0),
            0u)
      << m;
  // Version 1 is committed; nothing of migration 2 is left.
  EXPECT_EQ(user_version(db), 1);
  EXPECT_TRUE(has_table(db, "passes"));
  EXPECT_FALSE(has_table(db, "acks"));
  Statement cols(db, "SELECT count(*) FROM pragma_table_info('passes') WHERE name='reason'");
  ASSERT_TRUE(cols.step());
  EXPECT_EQ(cols.int64(0), 0);
  // The fixed migration applies afterwards.
  EXPECT_EQ(migrate(db, kTwoVersions), 2);
}

TEST(SqliteMigrations, VersionsMustBeNumberedFromOneWithoutGaps) {
  EXPECT_EQ(latest_version({}), 0);
  const std::vector<Migration> gap{{1, "0001_a.sql", "SELECT 1;"}, {3, "0003_c.sql", "SELECT 1;"}};
  EXPECT_THROW(latest_version(gap), std::logic_error);
}

TEST_F(SqliteTest, StateFileCreatesItsDirectoryMigratesAndNamesItsKind) {
  const auto nested = dir_ / "var" / "state.sqlite";
  {
    StateFile db(nested, "fleet-solver state file", kTwoVersions);
    EXPECT_EQ(user_version(db), 2);
    db.exec("INSERT INTO passes(pass_id, n) VALUES('p1', 3)");
  }
  StateFile again(nested, "fleet-solver state file", kTwoVersions);  // already at 2: nothing re-run
  Statement st(again, "SELECT n FROM passes WHERE pass_id='p1'");
  ASSERT_TRUE(st.step());
  EXPECT_EQ(st.int64(0), 3);

  const auto junk = dir_ / "junk.sqlite";
  std::ofstream(junk, std::ios::binary) << "definitely not SQLite, but long enough to have a header of 100 bytes ....."
                                           "..............................................................";
  const std::string m = message_of([&] { StateFile db(junk, "vehicle-agent spool", kTwoVersions); });
  EXPECT_NE(m.find("vehicle-agent spool"), std::string::npos) << m;
  EXPECT_EQ(m.rfind(junk.string(), 0), 0u) << m;
}
