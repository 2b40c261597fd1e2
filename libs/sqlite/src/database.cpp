#include "roadfleet/sqlite/database.h"

#include <sqlite3.h>
#include <spdlog/spdlog.h>

#include "roadfleet/sqlite/statement.h"

namespace roadfleet::sqlite {

Database::Database(const std::filesystem::path& file, OpenOptions options) : path_(file), options_(std::move(options)) {
  if (!options_.read_only && options_.create_parent_directories && file.has_parent_path())
    std::filesystem::create_directories(file.parent_path());
  const int flags = options_.read_only ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  if (sqlite3_open_v2(path_.c_str(), &db_, flags | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close_v2(db_);
    db_ = nullptr;
    throw Error(path_.string() + ": cannot open " + options_.kind + ": " + msg);
  }
  try {
    configure();
  } catch (...) {
    sqlite3_close_v2(db_);
    db_ = nullptr;
    throw;
  }
}

void Database::configure() {
  sqlite3_extended_result_codes(db_, 1);
  sqlite3_busy_timeout(db_, options_.busy_timeout_ms);
  // The first statement that reads the header tells a file that is not a database.
  if (const int rc = sqlite3_exec(db_, "SELECT count(*) FROM sqlite_master", nullptr, nullptr, nullptr);
      rc != SQLITE_OK) {
    const int primary = rc & 0xff;
    if (primary == SQLITE_CANTOPEN || primary == SQLITE_READONLY || primary == SQLITE_PERM)
      throw Error(path_.string() + ": cannot open " + options_.kind + ": " + sqlite3_errmsg(db_) +
                  " (a WAL file needs its directory writable: read-only file or directory?)");
    if (primary == SQLITE_NOTADB || primary == SQLITE_CORRUPT)
      throw Error(path_.string() + ": not a " + options_.kind + " (SQLite: " + sqlite3_errmsg(db_) + ")");
    throw Error(path_.string() + ": cannot read " + options_.kind + ": " + sqlite3_errmsg(db_));
  }
  // SQLite falls back to read-only when the file or its directory cannot be written:
  // a writer must fail here, naming the file, not at its first write.
  if (!options_.read_only && sqlite3_db_readonly(db_, "main") == 1)
    throw Error(path_.string() + ": cannot open " + options_.kind +
                " for writing (the file or its directory is read-only)");
  if (!options_.read_only) {
    Statement wal(*this, "PRAGMA journal_mode=WAL");
    if (wal.step() && wal.text(0) != "wal")
      spdlog::warn("{}: journal mode is '{}', not WAL", path_.string(), wal.text(0));
    exec("PRAGMA synchronous=NORMAL");
  }
  if (options_.foreign_keys) exec("PRAGMA foreign_keys=ON");
  if (options_.check_integrity) {
    std::string problems;
    try {
      Statement qc(*this, "PRAGMA quick_check(5)");
      while (qc.step())
        if (const std::string row = qc.text(0); row != "ok") problems += (problems.empty() ? "" : "; ") + row;
    } catch (const Error& e) {  // so damaged that the check itself fails
      problems = e.what();
    }
    if (!problems.empty())
      throw Error(path_.string() + ": " + options_.kind + " is damaged (PRAGMA quick_check: " + problems +
                  "); move it aside to start with an empty one, or restore a backup");
  }
}

Database::~Database() {
  if (db_) sqlite3_close_v2(db_);
}

void Database::exec(std::string_view sql) {
  char* err = nullptr;
  const std::string text(sql);
  if (sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    constexpr std::size_t kShown = 120;
    throw Error(path_.string() + ": " + msg + " (in: " + text.substr(0, kShown) + (text.size() > kShown ? "..." : "") +
                ")");
  }
}

int Database::changes() const { return sqlite3_changes(db_); }

void Database::fail(std::string_view what) const {
  throw Error(path_.string() + ": " + std::string(what) + ": " + sqlite3_errmsg(db_));
}

}  // namespace roadfleet::sqlite
