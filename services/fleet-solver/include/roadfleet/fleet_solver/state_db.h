#pragma once
// The fleet-solver's state file (libs/sqlite: WAL, busy timeout; schema
// services/fleet-solver/schema/NNNN_*.sql, version in PRAGMA user_version): what it needs
// to restart without losing anything it acked. Rows only; SolverCore decides what they mean.
// Accepted passes keep their body (schema 3: pass_body.h; older rows their fleet-pass/1
// text) and (schema 2) their section segments, the samples a section solve reads
// (load_segments) so that the solver need not hold them. Since schema 3 a pass's
// segments may follow its row in a later transaction (record_segments): it is acked
// once its row is committed.
//
// Not thread-safe: one thread at a time (SolverCore serializes with its db mutex).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "roadfleet/pipeline/pass_segment.h"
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
    std::string csv;     ///< fleet-pass/1 text of an accepted pass stored before schema 3 (else empty)
    std::string body;    ///< pass_body.h encoding of an accepted pass (schema 3; else empty)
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
  /// A wheelbase the fleet's check corrected (pipeline/fleet_wheelbase.h).
  struct StoredWheelbase {
    std::string vehicle_id;
    double wheelbase_m = 0.0;  ///< placed with
    double previous_m = 0.0;   ///< before the correction
    int state = 0;             ///< 1: corrected, to be confirmed; 2: confirmed or put back (done)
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
  /// The stored pass with this id (its text if accepted); nullopt if never stored.
  std::optional<StoredPass> find_pass(const std::string& pass_id);
  /// Number of accepted passes.
  std::size_t accepted_passes();
  /// (vehicle_id, model) of every vehicle with an accepted pass.
  std::vector<std::pair<std::string, std::string>> vehicle_models();
  /// Accepted passes without stored segments and not known to cover no section (a file of
  /// schema 1, or acked and committed but not map matched before a stop).
  std::vector<std::string> passes_without_segments();
  /// Those of them never map matched (no pass-section link either): acked, then stopped
  /// before their segments were committed. Their sections have not seen them.
  std::vector<std::string> passes_never_matched();

  /// Every stored segment without its samples (the three arrays empty), one at a time:
  /// what scheduling needs (pass, vehicle, model, section).
  void for_each_segment_header(const std::function<void(const PassSegment&)>& visit);
  /// The segments of `section_id` of the given passes, with their samples, in the order
  /// of `pass_ids` (a pass without a segment there is skipped). Throws sqlite::Error,
  /// also for a blob whose size does not match its n_samples.
  std::vector<PassSegment> load_segments(const std::string& section_id, const std::vector<std::string>& pass_ids);
  /// Stores segments (with their samples; replacing rows of the same section and pass) in one transaction.
  void add_segments(const std::vector<PassSegment>& segments);
  std::vector<StoredSection> sections();
  std::vector<StoredCalibration> calibrations();
  std::vector<StoredWheelbase> vehicle_wheelbases();
  /// One transaction: the vehicle's corrected wheelbase (replacing its row), with
  /// forget_calibration its stored calibration deleted (estimated with the old wheelbase),
  /// and `sections` (solved with the old one) marked dirty: a restart solves them again.
  void record_wheelbase_correction(const StoredWheelbase& wheelbase, bool forget_calibration,
                                   const std::vector<std::string>& sections,
                                   std::int64_t updated_unix_ns);

  /// One transaction: the pass (replacing a row of the same id) and, for each segment
  /// (section it covers), the segment with its samples, the pass-section link and the
  /// section marked dirty. Segments' pass_id must be pass.pass_id.
  void record_pass(const StoredPass& pass, std::int64_t received_unix_ns, const std::vector<PassSegment>& segments);
  struct PassRecord {
    StoredPass pass;
    std::vector<PassSegment> segments;
  };
  /// record_pass for several passes in one transaction (a batch of the ingest): all are
  /// stored or, on an error (sqlite::Error), none.
  void record_passes(const std::vector<PassRecord>& passes, std::int64_t received_unix_ns);
  /// One transaction: the segments of stored passes as record_pass stores them (with the
  /// pass-section links and their sections marked dirty); each of `unmatched_pass_ids`
  /// (map matched, covering no section) is marked so that a restart does not match it again.
  void record_segments(const std::vector<PassSegment>& segments, const std::vector<std::string>& unmatched_pass_ids);
  /// One transaction: the section's row and the calibrations the solve changed.
  void record_solve(const SectionSolve& solve, const std::vector<StoredCalibration>& calibrations);
  /// The section's stored revision becomes max(stored, revision) (a revision learned
  /// from the store); creates the row if missing.
  void raise_revision(const std::string& section_id, std::uint32_t revision);

 private:
  sqlite::StateFile db_;
};

}  // namespace roadfleet::services
