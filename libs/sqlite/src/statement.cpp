#include "roadfleet/sqlite/statement.h"

#include <sqlite3.h>

namespace roadfleet::sqlite {

Statement::Statement(Database& db, std::string_view sql) : db_(db) {
  if (sqlite3_prepare_v2(db.handle(), sql.data(), static_cast<int>(sql.size()), &stmt_, nullptr) != SQLITE_OK)
    db_.fail("SQLite prepare failed for '" + std::string(sql) + "'");
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement& Statement::check(int rc, const char* what) {
  if (rc != SQLITE_OK) db_.fail(what);
  return *this;
}

Statement& Statement::bind(int i, std::int64_t v) { return check(sqlite3_bind_int64(stmt_, i, v), "SQLite bind failed"); }

Statement& Statement::bind(int i, double v) { return check(sqlite3_bind_double(stmt_, i, v), "SQLite bind failed"); }

Statement& Statement::bind(int i, std::string_view v) {
  // A null data pointer would bind NULL: an empty view is the empty text.
  const char* p = v.data() ? v.data() : "";
  return check(sqlite3_bind_text(stmt_, i, p, static_cast<int>(v.size()), SQLITE_TRANSIENT), "SQLite bind failed");
}

Statement& Statement::bind_blob(int i, const void* data, std::size_t size) {
  static const char kEmpty = 0;  // a null pointer would bind NULL
  const void* p = size == 0 || !data ? static_cast<const void*>(&kEmpty) : data;
  return check(sqlite3_bind_blob64(stmt_, i, p, static_cast<sqlite3_uint64>(size), SQLITE_TRANSIENT),
               "SQLite bind failed");
}

Statement& Statement::bind_null(int i) { return check(sqlite3_bind_null(stmt_, i), "SQLite bind failed"); }

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  db_.fail("SQLite step failed");
}

void Statement::run() {
  while (step()) {
  }
}

void Statement::reset() { sqlite3_reset(stmt_); }

bool Statement::is_null(int c) const { return sqlite3_column_type(stmt_, c) == SQLITE_NULL; }
std::int64_t Statement::int64(int c) const { return sqlite3_column_int64(stmt_, c); }
double Statement::real(int c) const { return sqlite3_column_double(stmt_, c); }

std::string Statement::text(int c) const {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, c));
  return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, c))) : std::string();
}

std::string Statement::blob(int c) const { return std::string(blob_view(c)); }

std::string_view Statement::blob_view(int c) const {
  const auto* p = static_cast<const char*>(sqlite3_column_blob(stmt_, c));
  return p ? std::string_view(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, c))) : std::string_view();
}

}  // namespace roadfleet::sqlite
