#pragma once
// Schema migrations of the profile store, embedded at build time from
// libs/store/schema/NNNN_*.sql (the single source of truth for the schema; applied by
// libs/sqlite migrations.h).
#include <vector>

#include "roadfleet/sqlite/migrations.h"

namespace roadfleet {

using SchemaMigration = sqlite::Migration;

/// Every migration in version order 1, 2, ..., N (N = the schema version this build knows).
const std::vector<SchemaMigration>& schema_migrations();

}  // namespace roadfleet
