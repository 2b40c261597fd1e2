#pragma once
// Schema migrations of the profile store, embedded at build time from
// libs/store/schema/NNNN_*.sql (the single source of truth for the schema).
#include <string_view>
#include <vector>

namespace roadfleet {

struct SchemaMigration {
  int version;              ///< PRAGMA user_version after this migration
  std::string_view file;    ///< e.g. "0001_initial.sql"
  std::string_view sql;     ///< statements, executed in one transaction
};

/// Every migration in version order 1, 2, ..., N (N = the schema version this build knows).
const std::vector<SchemaMigration>& schema_migrations();

}  // namespace roadfleet
