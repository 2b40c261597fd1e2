#pragma once
// The fleet-solver's logic without DDS (services/fleet-solver/src/main.cpp wires it):
//
//  on_chunk (any thread, cheap) -> ingest thread: takes what is queued as one batch
//    (max_batch_passes); reassembles chunks (PassReassembler), validates in arrival order
//    (pass_validation.h; a pass with fewer than map_matching.min_fixes fixes near any
//    road is rejected here, as map matching would), stores the batch's passes (pass_body.h)
//    in the state DB in ONE transaction, THEN acks each (accepted or rejected, with the
//    reason) -> match thread: map matches and cuts (segment_pass) each committed batch on
//    the worker pool (worker_pool.h), in commit order, and stores the segments in one
//    transaction; only then are their sections dirty. An acked pass is committed; one
//    acked but not yet matched at a stop is matched on the next start. A pass that turns
//    out to cover no section stays accepted (logged, marked in the state DB).
//    Every pass is acked; a pass id seen before is acked again with
//    the stored verdict (agents resend after reconnects) when its content is the same
//    (the stored body compared, no re-encoding), and rejected as a reused id, without
//    touching the stored pass, when it differs.
//    A failed transaction acks none of its batch (the agents resend). The passes waiting
//    for the match thread count towards max_queued_bytes (back-pressure).
//  Hostile input (docs/topics.md, README "Hostile input and load"): a chunk larger than
//    limits.max_chunk_samples is rejected on the listener thread, never queued; the ingest
//    queue holds at most max_queued_bytes (the listener waits: DDS flow control then
//    holds the writers); partial passes are bounded by partial_limits (a refused chunk is
//    not acked, the agent resends) and expire after chunk_timeout; at most
//    max_pending_resolves resolve queries wait (more get "internal error: busy").
//  solve threads (solve_threads, one per core by default): a section becomes due
//    `debounce_idle_s` after the ingest went quiet, or `debounce_s` after its last new pass
//    (while the ingest is busy: at most `debounce_max_s` after it became dirty); it is
//    solved (solve_section, same code as `fleetctl solve`; from the passes of the last
//    pass_window_days when set) when it has at least
//    min_distinct_vehicles distinct vehicles, or all its vehicles are calibrated and
//    fast_path is on (no search: the calibrated parameters, section_eligibility.h).
//    Due sections are taken most-distinct-vehicles first (those dirty for more than
//    debounce_max_s before all others: a flood starves none) so the
//    CalibrationBook fills on the best covered sections; two solves run at the same time
//    only when neither reads a vehicle whose calibration the other estimates, and no
//    section passed over ahead of them does (D25): the results are those of one thread.
//    Before a solve, the section's estimated half-car wheelbases are measured against the
//    fleet's road (check_wheelbases; pipeline/fleet_wheelbase.h, D37): a vehicle's
//    correction, once its measurements over the sections agree, places its later solves
//    and passes, is confirmed or put back by the measurements at it, and when it moves the
//    wheelbase by more than fleet_resolve_correction its other sections are solved again.
//    A solved section gets revision+1
//    and is published with the calibrations it produced. Query "resolve" {section_id}
//    re-solves now and replies (query_protocol.h: bad request without section_id, not
//    found for an unknown section or one without a profile, internal error if it fails).
//
// State DB (state_db.h; SQLite, WAL): passes (accepted with their fleet-pass/1 text,
// rejected with the reason), pass_segments (each accepted pass's section segments with
// their samples), sections (revision, dirty), calibrations. Memory holds no pass data
// (docs/decisions.md D24): per section the headers of the segments within the pass
// window (pass, vehicle, model; what scheduling needs), and a solve reads the samples of
// the passes it uses (section_passes.h: window, at most max_section_passes) from the DB;
// a pass id's verdict and stored text are looked up in the DB. On start the headers are
// read back (passes of an older file without segments are segmented again), the book
// restored and dirty sections re-queued: nothing acked is lost.
//
// Revisions never go back (also when the state DB is lost): the service feeds every
// sample it sees on fleet/section_profiles and fleet/vehicle_calibrations (the store's
// transient-local state, its republications, our own echo) to on_profile_seen /
// on_calibration_seen. A revision above ours is adopted (and kept in the state DB), so the
// next solve publishes above it; a sample at or above one this process published, with
// other content, means ours did not reach the store: the section is solved again on top
// of it. A store revision below our stored one for a section not published since start
// means the last solve before a crash never reached the store: solved again likewise.
// Nothing is published during the first `revision_sync_s` (the store's state arrives).
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "roadfleet.h"
#include "roadfleet/fleet_solver/pass_validation.h"
#include "roadfleet/fleet_solver/state_db.h"
#include "roadfleet/fleet_solver/worker_pool.h"
#include "roadfleet/geo/map_matching.h"
#include "roadfleet/geo/road_network.h"
#include "roadfleet/pipeline/fleet_wheelbase.h"
#include "roadfleet/pipeline/section_solver.h"
#include "roadfleet/services/pass_convert.h"
#include "roadfleet/services/query_protocol.h"

namespace roadfleet::services {

struct SolverSettings {
  std::filesystem::path state_db;
  std::string solver_id = "fleet-solver-1";
  double debounce_s = 1.0;
  /// A dirty section is also due once the ingest has been quiet (nothing queued or being
  /// reassembled) this long: the end of a campaign does not wait for debounce_s.
  double debounce_idle_s = 0.2;
  /// While the ingest stays busy (a burst being stored), a dirty section waits for it to
  /// go quiet, but at most this long after it became dirty.
  double debounce_max_s = 10.0;
  /// Threads solving sections (and map matching a batch of passes) at once; 0: one per
  /// hardware thread. Solves that could depend on each other's calibrations are not run
  /// at the same time (docs/decisions.md D25), so results do not depend on this number.
  std::size_t solve_threads = 1;
  /// Passes (chunks) the ingest takes from its queue for one state DB transaction.
  std::size_t max_batch_passes = 64;
  /// > 0: a section is solved from its passes that started within this many days before
  /// its newest pass (start time from the pass id); older passes saw the road as it was and
  /// are kept in the store's earlier revisions, not mixed into today's profile. 0: all.
  double pass_window_days = 0.0;
  /// > 0: a solve uses at most this many of the section's passes in the window, newest
  /// first one per vehicle in turn (section_passes.h); bounds a solve's memory and time.
  std::size_t max_section_passes = 0;
  std::chrono::seconds chunk_timeout{600};
  PassLimits limits{};
  ReassemblyLimits partial_limits{};
  std::size_t max_queued_bytes = 256u << 20;  ///< chunk payload waiting for the ingest thread
  std::size_t max_pending_resolves = 16;
  /// Seconds after start before the first section is published, so that the store's
  /// transient-local revisions are known first (0: at once; the service default is 3).
  double revision_sync_s = 0.0;
  /// Several fleet-solvers (docs/decisions.md D26, section_share.h): true for a section this
  /// solver solves; empty: every section. A dirty section that is not ours is set aside
  /// (its passes stay stored) until on_share_changed.
  std::function<bool(const std::string& section_id)> owns_section;
};

/// settings.solve_threads, 0 resolved to the hardware threads (at least 1).
std::size_t solver_threads(const SolverSettings& settings);

/// Where results go (DDS writers in the service, vectors in tests). Called from the
/// solver's threads; must be thread-safe.
struct SolverOutputs {
  std::function<void(const fleet::PassAck&)> ack;
  std::function<void(const fleet::SectionProfile&)> profile;
  std::function<void(const fleet::VehicleCalibration&)> calibration;
  std::function<void(const fleet::QueryReply&)> reply;
};

struct SolverStats {
  std::uint64_t chunks_received = 0;
  std::uint64_t passes_received = 0;   ///< complete passes (first time)
  std::uint64_t passes_accepted = 0;
  std::uint64_t passes_rejected = 0;
  std::uint64_t passes_duplicate = 0;
  std::uint64_t sections_solved = 0;   ///< solves that produced a profile
  std::uint64_t solves = 0;
  double solve_seconds_total = 0.0;
  std::size_t queue_length = 0;        ///< chunks waiting + sections dirty + requests + work in progress
  std::size_t partial_passes = 0;
  std::size_t sections_with_data = 0;
  std::size_t stored_passes = 0;       ///< accepted passes in the state DB
  std::size_t segments_in_window = 0;  ///< segment headers held (all sections, within the pass window)
  std::uint64_t chunks_oversized = 0;  ///< rejected by validate_chunk_size (also in passes_rejected)
  std::uint64_t chunks_refused = 0;    ///< PartialPassesFull: not acked, the agent resends
  std::uint64_t partial_passes_expired = 0;
  std::uint64_t passes_conflicting = 0;  ///< a known pass id with other content (also in passes_rejected)
  std::uint64_t resolves_refused = 0;    ///< more than max_pending_resolves waiting
  std::size_t partial_bytes = 0, queued_bytes = 0;
  std::uint64_t revisions_learned = 0; ///< section/vehicle revisions adopted from fleet/section_profiles, vehicle_calibrations
  std::uint64_t revision_conflicts = 0;  ///< our published revision did not reach the store: solved/published again
  std::uint64_t storage_errors = 0;    ///< state DB writes that failed (pass not acked, the agent resends)
  // Where the service path's time goes (wall seconds of the solver's threads; README "Benchmarks"):
  double convert_seconds_total = 0.0;  ///< DDS sample -> Pass (reassembly, copy, validation, duplicate lookup)
  double match_seconds_total = 0.0;    ///< map matching and cutting into section segments (segment_pass, after the ack)
  double encode_seconds_total = 0.0;   ///< the pass's stored body (pass_body.h)
  double commit_seconds_total = 0.0;   ///< state DB transactions of accepted/rejected passes and of their segments
  std::uint64_t commits = 0;           ///< those transactions (two per batch: its passes, then their segments)
  double load_seconds_total = 0.0;     ///< reading a solve's segment samples from the state DB
  std::uint64_t wheelbase_corrections = 0;  ///< vehicles' wheelbases corrected by the fleet's check (D37)
  std::uint64_t fast_path_solves = 0;  ///< solves on the calibrated fast path (also in solves)
  double fast_path_seconds_total = 0.0;
  std::size_t peak_solves_in_flight = 0;  ///< most sections solved at the same time (not a health counter)
  /// Heap in use (heap_in_use_bytes, service_main.h) when the last solve that left no other
  /// solve running ended: the solver's retained memory, without a solve's working set
  /// (tens of MiB) and without the freed peaks that VmRSS keeps (0: no solve yet).
  std::size_t heap_between_solves_bytes = 0;
  /// fleet/health counters: passes_received, passes_accepted, passes_rejected,
  /// passes_duplicate, chunks_received, sections_solved, sections_with_data,
  /// solve_seconds_total, queue_length, partial_passes, chunks_oversized, chunks_refused,
  /// partial_passes_expired, passes_conflicting, resolves_refused, partial_bytes, queued_bytes,
  /// revisions_learned, revision_conflicts, storage_errors, segments_in_window,
  /// heap_between_solves_mib; the timings
  /// convert_seconds_total, match_seconds_total, encode_seconds_total, commit_seconds_total,
  /// commits, load_seconds_total, fast_path_solves, fast_path_seconds_total, wheelbase_corrections.
  std::vector<std::pair<std::string, double>> health_counters() const;
};

class SolverCore {
 public:
  SolverCore(RoadNetwork network, PipelineConfig config, std::vector<Vehicle> known_vehicles, SolverSettings settings,
             SolverOutputs outputs);
  ~SolverCore();
  SolverCore(const SolverCore&) = delete;
  SolverCore& operator=(const SolverCore&) = delete;

  void on_chunk(const fleet::Pass& chunk);
  void on_query(const fleet::Query& query);
  /// Publishes every calibration of the book (e.g. on start-up).
  void publish_calibrations();
  /// A sample seen on fleet/section_profiles / fleet/vehicle_calibrations (any thread;
  /// see "Revisions never go back" above).
  void on_profile_seen(const fleet::SectionProfile& profile);
  void on_calibration_seen(const fleet::VehicleCalibration& calibration);
  /// True while the last state DB write failed (fleet/health "degraded").
  bool degraded() const;
  /// The live fleet-solvers changed (D26): the sections set aside are looked at again,
  /// those now ours solved unless another solver published them from the same passes.
  void on_share_changed();

  /// True when nothing is queued, due, dirty-and-solvable or running, within `timeout`.
  bool wait_idle(std::chrono::milliseconds timeout);
  SolverStats stats() const;
  const RoadNetwork& network() const { return net_; }

 private:
  struct Request {
    std::string section_id;
    std::optional<fleet::Query> query;  ///< set for "resolve"
  };
  struct Incoming;
  /// Vehicles a solve reads from the book and those whose calibration it writes.
  struct Footprint {
    bool solvable = false;
    std::set<std::string> reads, writes;
    bool conflicts(const Footprint& other) const;
  };
  void ingest_loop();
  void match_loop();
  void solve_loop();
  bool ingest_quiet_locked() const;
  bool near_network(const Pass& pass) const;
  bool match(std::vector<Incoming>& batch);  // false: its segments not stored (kept for a retry)
  std::optional<PipelineConfig> config_for_pass(const Pass& pass);
  void check_wheelbases(const Section& section, CalibrationBook& book, std::vector<PassSegment>& segs);
  void note_ingest_idle_locked();
  void handle_chunks(std::vector<fleet::Pass>& chunks);
  std::optional<Incoming> take_chunk(const fleet::Pass& chunk);
  void prepare(Incoming& in);
  void store_and_ack(std::vector<Incoming>& batch);
  std::optional<VehicleModel> find_model_locked(const std::string& vehicle_id) const;
  Footprint footprint_locked(const std::string& section_id) const;
  std::optional<Request> pick_locked(std::chrono::steady_clock::time_point now,
                                     std::chrono::steady_clock::time_point& next_due);
  void ack(const std::string& pass_id, const std::string& vehicle_id, bool accepted, const std::string& reason);
  void restore();
  std::size_t distinct_vehicles_locked(const std::string& section_id) const;
  void solve_one(const Request& request);
  void reply_error(const fleet::Query& q, QueryStatus status, const std::string& error);
  void add_headers_locked(std::vector<PassSegment> segments);

  RoadNetwork net_;
  NetworkProjector projector_;
  PipelineConfig config_;
  SolverSettings settings_;
  SolverOutputs out_;
  SolverStateDb state_;
  std::mutex db_mu_;  // state_ is used by one thread at a time

  mutable std::mutex mu_;
  std::condition_variable cv_;       // ingest queue / solve work / idle
  std::deque<fleet::Pass> chunks_;
  std::size_t queued_bytes_ = 0;   // chunk_payload_bytes of chunks_
  std::deque<std::vector<Incoming>> matching_;  // committed and acked batches, for the match thread
  std::size_t matching_bytes_ = 0;  // sample bytes of matching_ and of the batch being matched
  bool matching_busy_ = false;
  bool ingest_busy_ = false, stop_ = false;
  std::size_t solves_busy_ = 0;
  std::optional<std::chrono::steady_clock::time_point> ingest_idle_since_;  // nothing queued or partial since
  std::map<std::string, Footprint> in_flight_;  // sections being solved
  std::map<std::string, std::optional<VehicleModel>> batch_models_;  // ingest: models before its batch
  PassReassembler reassembler_;
  std::map<std::string, std::vector<PassSegment>> segments_;      // by section: headers (no samples), in the window
  std::map<std::string, std::chrono::steady_clock::time_point> dirty_;  // section -> last change
  std::map<std::string, std::chrono::steady_clock::time_point> dirty_since_;  // section -> first new pass not solved
  std::set<std::string> waiting_;   // dirty but not solvable yet (too few vehicles)
  std::set<std::string> foreign_;   // dirty but another solver's (settings_.owns_section, D26)
  std::map<std::string, std::pair<std::uint32_t, std::string>> solved_elsewhere_;  // section -> (revision, passes_digest) another solver published
  std::deque<Request> requests_;    // resolve queries
  std::map<std::string, VehicleModel, std::less<>> models_;
  std::set<std::pair<std::string, double>> wheelbases_checked_;  // (vehicle, given wheelbase) checked by an estimate once
  std::map<std::string, SolverStateDb::StoredWheelbase> corrected_wheelbases_;  // by vehicle: the fleet check's (D37)
  // The fleet check's measurements by vehicle, section: at the placement the vehicle had
  // then, and (when those did not agree) at the nominal vehicle's wheelbase. Solve threads
  // change a vehicle's entry only in a solve that estimates it (D25 keeps those apart).
  struct WheelbaseLedger {
    std::map<std::string, std::pair<double, std::vector<MeasuredWheelbase>>> at_placement, at_nominal;
  };
  std::map<std::string, WheelbaseLedger> wheelbase_ledger_;  // under mu_
  std::map<std::string, std::uint32_t> revisions_;
  std::map<std::string, std::uint32_t> calibration_revisions_;
  using Stamp = std::pair<std::uint32_t, std::int64_t>;  // (revision, updated_unix_ns)
  std::map<std::string, Stamp> published_;               // section -> what this process published last
  std::map<std::string, Stamp> published_calibrations_;  // vehicle -> likewise
  std::set<std::string> seen_;                           // sections seen on fleet/section_profiles
  std::chrono::steady_clock::time_point sync_until_;
  bool sync_checked_ = false;
  bool degraded_ = false;
  CalibrationBook book_;            // solve thread (and restore) only, plus book_mu_ for readers
  mutable std::mutex book_mu_;
  SolverStats stats_;

  WorkerPool pool_;  // helpers of the match thread for a batch's map matching
  std::thread ingest_thread_;
  std::thread match_thread_;
  std::vector<std::thread> solve_threads_;
};

}  // namespace roadfleet::services
