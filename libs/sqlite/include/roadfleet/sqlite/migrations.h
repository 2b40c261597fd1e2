#pragma once
// Versioned schema migrations. A database's schema is the files
// <schema folder>/NNNN_description.sql, numbered 1, 2, ... without gaps: the single
// source of truth, embedded at build time (cmake/roadfleet.cmake,
// roadfleet_sql_migrations). The file's version is PRAGMA user_version: migration N
// brings version N-1 to N. Each migration runs in its own transaction together with its
// user_version bump, so a failed migration leaves the file at the previous version.
// (Statements that cannot run in a transaction, e.g. VACUUM, do not belong in migrations.)
#include <string_view>
#include <vector>

#include "roadfleet/sqlite/database.h"

namespace roadfleet::sqlite {

/// The file's schema is unusable by this program: newer than it knows, not yet migrated
/// (read-only), or a migration failed. what() starts with the file path.
class SchemaError : public Error {
 public:
  using Error::Error;
};

struct Migration {
  int version;            ///< PRAGMA user_version after this migration
  std::string_view file;  ///< e.g. "0001_initial.sql"
  std::string_view sql;   ///< statements, executed in one transaction
};

/// PRAGMA user_version of the open file (0 for a new file).
int user_version(Database& db);

/// Schema version a migration list brings a file to (its last version; 0 if empty).
/// Throws std::logic_error unless the versions are 1, 2, ..., N.
int latest_version(const std::vector<Migration>& migrations);

/// Applies the migrations the file has not had, up to `target_version` (0: all), and
/// returns the file's version afterwards. Throws SchemaError when the file's version is
/// newer than the list knows ("<path>: schema version 9 is newer than this program
/// knows (2); use a newer roadfleet build"), or when a migration fails (rolled back;
/// the message names the migration file and the version the file stays at).
int migrate(Database& db, const std::vector<Migration>& migrations, int target_version = 0);

/// For read-only opening: throws SchemaError unless the file is at latest_version().
void require_latest(Database& db, const std::vector<Migration>& migrations);

/// A service's own state file (the fleet-solver's state, a vehicle-agent's spool): opened
/// read-write with its directory created, its integrity checked (OpenOptions::check_integrity), and migrated to the latest schema. `kind` names
/// the file in errors ("<path>: not a vehicle-agent spool").
class StateFile : public Database {
 public:
  StateFile(const std::filesystem::path& file, std::string kind, const std::vector<Migration>& migrations);
};

}  // namespace roadfleet::sqlite
