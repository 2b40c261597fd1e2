#pragma once
// A prepared statement on one Database (RAII). Parameters are numbered from 1, columns
// from 0. step() returns true while a row is available; run() steps to the end.
// Errors: sqlite::Error naming the database file.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "roadfleet/sqlite/database.h"

struct sqlite3_stmt;

namespace roadfleet::sqlite {

class Statement {
 public:
  Statement(Database& db, std::string_view sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, int value) { return bind(index, static_cast<std::int64_t>(value)); }
  Statement& bind(int index, double value);
  /// Text (an empty view binds '' , not NULL).
  Statement& bind(int index, std::string_view value);
  Statement& bind(int index, const char* value) { return bind(index, std::string_view(value)); }
  Statement& bind(int index, const std::string& value) { return bind(index, std::string_view(value)); }
  /// Blob of `size` bytes (zero bytes bind an empty blob, not NULL).
  Statement& bind_blob(int index, const void* data, std::size_t size);
  Statement& bind_blob(int index, std::string_view bytes) { return bind_blob(index, bytes.data(), bytes.size()); }
  Statement& bind_null(int index);

  /// Next row: true while one is available, false when done.
  bool step();
  /// Steps to the end (statements without rows).
  void run();
  /// Back to before the first row, bindings kept (to run it again).
  void reset();

  bool is_null(int column) const;
  std::int64_t int64(int column) const;
  double real(int column) const;
  std::string text(int column) const;
  std::string blob(int column) const;
  /// The column's bytes, valid until the next step()/reset().
  std::string_view blob_view(int column) const;

 private:
  Statement& check(int rc, const char* what);
  Database& db_;
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace roadfleet::sqlite
