#pragma once
// The vehicle agent's local spool (libs/sqlite: WAL; schema
// services/vehicle-agent/schema/NNNN_*.sql): every pass stays until the solver acks it.
// An acked pass keeps a row without its data (so replaying the same source after a
// restart does not send it again); unacked passes are resent after reconnects/restarts.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "roadfleet/passfile/pass.h"
#include "roadfleet/sqlite/database.h"
#include "roadfleet/sqlite/migrations.h"

namespace roadfleet::services {

/// The spool's migrations, embedded from services/vehicle-agent/schema/*.sql.
const std::vector<sqlite::Migration>& spool_migrations();

class PassSpool {
 public:
  struct Counts {
    std::size_t pending = 0, accepted = 0, rejected = 0;
    std::uint64_t pending_bytes = 0;  ///< fleet-pass/1 text of the unacked passes
  };
  enum class AddResult { added, known, full };
  /// Opens (creating it and its directory) and migrates the file; throws sqlite::Error.
  explicit PassSpool(const std::filesystem::path& file);

  /// Stores a pass (fleet-pass/1 text) unless its id is already known; true if added.
  bool add(const Pass& pass);
  /// As add(), but a pass that would take the unacked data above `max_pending_bytes`
  /// (0: no limit) is not stored (full). A pass is always taken into an empty spool, so
  /// one larger than the limit does not block the agent.
  AddResult add(const Pass& pass, std::uint64_t max_pending_bytes);
  /// Records the solver's verdict and drops the data; false if the id is unknown or
  /// already acked.
  bool acknowledge(const std::string& pass_id, bool accepted, const std::string& reason);
  bool contains(const std::string& pass_id) const;
  /// Ids of unacked passes, oldest first.
  std::vector<std::string> pending() const;
  std::optional<Pass> load(const std::string& pass_id) const;
  Counts counts() const;

 private:
  mutable std::mutex mu_;
  mutable sqlite::Database db_;
};

/// Passes of a source for one vehicle: a fleet-pass/1 file, a directory of them, or
/// "simulate" (libs/scenario with `scenario_yaml`). Empty vehicle_id: every pass.
/// Throws std::runtime_error naming the file / vehicle on problems.
std::vector<Pass> load_source_passes(const std::string& source, const std::string& vehicle_id,
                                     const std::filesystem::path& scenario_yaml);

}  // namespace roadfleet::services
