#pragma once
// The fleet-solver's state file (libs/sqlite: WAL, busy timeout; schema
// services/fleet-solver/schema/NNNN_*.sql, version in PRAGMA user_version): what it needs
// to restart without losing anything it acked. Rows only; SolverCore decides what they mean.
//
// Not thread-safe: one thread at a time (SolverCore serializes with its db mutex).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "roadfleet/sqlite/database.h"
#include "roadfleet/sqlite/migrations.h"

namespace roadfleet::services {

/// The state file's migrations, embedded from services/fleet-solver/schema/*.sql.
const std::vector<sqlite::Migration>& solver_state_migrations();

class SolverStateDb {
 public:
  struct StoredPass {
    std::string pass_id, vehicle_id, model;
    bool accepted = false;
    std::string reason;  ///< why it was rejected (empty when accepted)
    std::string csv;     ///< fleet-pass/1 text of an accepted pass (empty when rejected)
  };
  struct StoredSection {
    std::string section_id;
    std::uint32_t revision = 0;
    bool dirty = false;  ///< has passes not yet in a published solve
  };
  struct StoredCalibration {
    std::string vehicle_id, model;
    std::vector<double> parameters;
    std::uint32_t n_sections = 0;
    double objective = 0.0;
    std::uint32_t revision = 0;
  };
  /// The outcome of one section solve.
  struct SectionSolve {
    std::string section_id;
    std::uint32_t revision = 0;  ///< stored as max(stored, revision)
    bool still_dirty = false;    ///< new passes arrived during the solve
    std::string status;
    double iri_m_per_km = 0.0;
    std::size_t n_passes = 0, n_vehicles = 0;
    std::int64_t updated_unix_ns = 0;
  };

  /// Opens (creating it and its directory) and migrates the file; throws sqlite::Error.
  explicit SolverStateDb(const std::filesystem::path& file);

  /// Every stored pass, one at a time (a pass's text is freed before the next is read).
  void for_each_pass(const std::function<void(const StoredPass&)>& visit);
  std::vector<StoredSection> sections();
  std::vector<StoredCalibration> calibrations();

  /// One transaction: the pass (replacing a row of the same id) and, for each section it
  /// covers, the pass-section link and the section marked dirty.
  void record_pass(const StoredPass& pass, std::int64_t received_unix_ns, const std::vector<std::string>& section_ids);
  /// One transaction: the section's row and the calibrations the solve changed.
  void record_solve(const SectionSolve& solve, const std::vector<StoredCalibration>& calibrations);
  /// The section's stored revision becomes max(stored, revision) (a revision learned
  /// from the store); creates the row if missing.
  void raise_revision(const std::string& section_id, std::uint32_t revision);

 private:
  sqlite::Database db_;
};

}  // namespace roadfleet::services
