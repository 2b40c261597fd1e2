#pragma once
// One SQLite connection (RAII), the base of every roadfleet database file: the profile
// store (libs/store), the fleet-solver's state file and the vehicle-agent's spool.
//
// Opening: read-write (created if missing) or read-only; busy timeout; extended result
// codes; the file's header is read at once, so that a file that is not a database fails
// here with "<path>: not a <kind>". Read-write files are put in WAL mode with
// synchronous=NORMAL: readers do not block the writer, and a commit survives a process
// crash (only a power loss can lose the last commits before a checkpoint).
//
// Errors: sqlite::Error, what() starts with the file path. Threads: a connection is used
// by one thread at a time (callers serialize, e.g. with their own mutex).
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

struct sqlite3;

namespace roadfleet::sqlite {

/// A database file is unusable: cannot open, not a database, failed statement.
/// what() starts with the file path.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct OpenOptions {
  /// What the file is, in messages: "<path>: not a <kind>", "cannot open <kind>".
  std::string kind = "SQLite database";
  /// Open an existing file read-only (no WAL switch, no writes).
  bool read_only = false;
  /// Create the file's directory first (service state files); otherwise a missing
  /// directory is an Error.
  bool create_parent_directories = false;
  int busy_timeout_ms = 5000;
  /// PRAGMA foreign_keys=ON.
  bool foreign_keys = false;
  /// PRAGMA quick_check at open: a file whose pages are damaged fails here ("<path>:
  /// <kind> is damaged: ..."), not later on some read. O(file size): service state files.
  bool check_integrity = false;
};

class Database {
 public:
  /// Opens (read-write: creating) the file; throws Error naming it.
  explicit Database(const std::filesystem::path& file, OpenOptions options = {});
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  /// Runs one or more statements without results; throws Error naming the file.
  void exec(std::string_view sql);
  /// Rows changed by the last INSERT/UPDATE/DELETE.
  int changes() const;

  const std::filesystem::path& path() const { return path_; }
  const std::string& kind() const { return options_.kind; }
  bool read_only() const { return options_.read_only; }
  sqlite3* handle() const { return db_; }

  /// Throws Error("<path>: <what>: <SQLite's last error message>").
  [[noreturn]] void fail(std::string_view what) const;

 private:
  void configure();
  std::filesystem::path path_;
  OpenOptions options_;
  sqlite3* db_ = nullptr;
};

}  // namespace roadfleet::sqlite
