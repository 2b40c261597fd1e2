# Profile store: SQLite file of section-profile revisions and vehicle calibrations.
# Pure library (no DDS). The schema lives in schema/NNNN_*.sql (single source of truth),
# embedded at configure time as versioned migrations (libs/sqlite, version = NNNN).
roadfleet_library(store DEPS roadfleet::sqlite spdlog::spdlog)

roadfleet_sql_migrations(roadfleet_store DIR ${CMAKE_CURRENT_SOURCE_DIR}/schema NAMESPACE roadfleet
                         FUNCTION schema_migrations HEADER roadfleet/store/schema.h)

roadfleet_tests(store)
roadfleet_benchmark(store)
