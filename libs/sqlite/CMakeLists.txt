# The one SQLite layer: RAII connection (WAL, busy timeout), prepared statements,
# transactions and versioned migrations. Used by libs/store (profile store), the
# fleet-solver's state file and the vehicle-agent's spool. No DDS here.
roadfleet_library(sqlite DEPS SQLite::SQLite3 spdlog::spdlog)
roadfleet_tests(sqlite)
