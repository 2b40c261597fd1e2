#include "roadfleet/fleet_solver/solver_core.h"

#include "roadfleet/fleet_solver/section_passes.h"
#include "roadfleet/fleet_solver/section_share.h"

#include <algorithm>
#include <sstream>

#include <spdlog/spdlog.h>

#include "roadfleet/passfile/pass_csv.h"
#include "roadfleet/pipeline/section_eligibility.h"
#include "roadfleet/pipeline/known_vehicles.h"
#include "roadfleet/services/section_result_convert.h"
#include "roadfleet/sqlite/database.h"

namespace roadfleet::services {
namespace {
using Clock = std::chrono::steady_clock;

/// The segment without its samples: what the solver keeps in memory (D24). (Move-assigned
/// empty vectors: `= {}` would keep the capacity, i.e. the samples' memory.)
PassSegment header_only(PassSegment s) {
  s.accel_mps2 = std::vector<double>();
  s.pitch_rate_radps = std::vector<double>();
  s.front_chainage_m = std::vector<double>();
  return s;
}

}  // namespace

SolverCore::SolverCore(RoadNetwork network, PipelineConfig config, std::vector<Vehicle> known_vehicles,
                       SolverSettings settings, SolverOutputs outputs)
    : net_(std::move(network)),
      projector_(net_),
      config_(std::move(config)),
      settings_(std::move(settings)),
      out_(std::move(outputs)),
      state_(settings_.state_db),
      reassembler_(settings_.partial_limits),
      book_(make_calibration_book(config_)) {
  settings_.limits.min_fixes = std::max(settings_.limits.min_fixes, config_.map_matching.min_fixes);
  add_known_vehicles(known_vehicles, book_, config_);  // calibrations and wheelbases, as fleetctl solve
  for (const Vehicle& v : known_vehicles) models_[v.vehicle_id] = v.model();
  restore();
  sync_until_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(std::max(0.0, settings_.revision_sync_s)));
  ingest_thread_ = std::thread([this] { ingest_loop(); });
  solve_thread_ = std::thread([this] { solve_loop(); });
}

SolverCore::~SolverCore() {
  {
    std::lock_guard lk(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  ingest_thread_.join();
  solve_thread_.join();
}

void SolverCore::restore() {
  // A file of schema 1 (or one whose segments are missing): segment those passes once and store them.
  std::size_t n_backfilled = 0;
  for (const auto& id : state_.passes_without_segments()) {
    const auto stored = state_.find_pass(id);
    if (!stored || !stored->accepted) continue;
    try {
      std::istringstream in(stored->csv);
      const Pass pass = parse_pass_csv(in, "state:" + id);
      auto segs = segment_pass(projector_, pass, config_);
      for (auto& s : segs) s.pass_id = id;
      state_.add_segments(segs);
      ++n_backfilled;
    } catch (const sqlite::Error&) {
      throw;  // the file cannot be written: the service cannot start
    } catch (const std::exception& e) {
      spdlog::error("state: stored pass {} cannot be restored: {}", id, e.what());
    }
  }
  for (const auto& [vehicle, model] : state_.vehicle_models())
    if (const auto m = parse_vehicle_model(model)) models_[vehicle] = *m;
  std::vector<PassSegment> headers;
  state_.for_each_segment_header([&](const PassSegment& s) { headers.push_back(s); });
  add_headers_locked(std::move(headers));
  for (const auto& s : state_.sections()) {
    revisions_[s.section_id] = s.revision;
    if (s.dirty) dirty_[s.section_id] = Clock::now();
  }
  for (const auto& c : state_.calibrations()) {
    if (const auto* k = book_.find(c.vehicle_id); k && k->known) continue;
    fleet::VehicleCalibration v;
    v.vehicle_id(c.vehicle_id);
    v.model(c.model);
    const auto model = parse_vehicle_model(c.model);
    if (model) v.parameter_names(parameter_names(*model));
    v.parameters(c.parameters);
    v.n_sections(c.n_sections);
    v.objective(c.objective);
    try {
      book_.set(from_dds(v));
      calibration_revisions_[v.vehicle_id()] = c.revision;
      if (model) models_[v.vehicle_id()] = *model;
    } catch (const std::exception& e) {
      spdlog::error("state: calibration of {} cannot be restored: {}", v.vehicle_id(), e.what());
    }
  }
  stats_.stored_passes = state_.accepted_passes();
  if (stats_.stored_passes)
    spdlog::info("state {}: {} accepted passes ({} segmented again), {} sections with {} segments in the window "
                 "({} dirty), {} calibrations",
                 settings_.state_db.string(), stats_.stored_passes, n_backfilled, segments_.size(),
                 stats_.segments_in_window, dirty_.size(), book_.size());
}

void SolverCore::add_headers_locked(std::vector<PassSegment> segments) {
  std::set<std::string> touched;
  for (auto& s : segments) {
    if (touched.insert(s.section_id).second) stats_.segments_in_window -= segments_[s.section_id].size();
    segments_[s.section_id].push_back(header_only(std::move(s)));
  }
  // Passes older than the window before a section's newest are never solved again: not kept.
  for (const auto& sid : touched) {
    auto& v = segments_[sid];
    v = within_window(std::move(v), settings_.pass_window_days);
    stats_.segments_in_window += v.size();
  }
  stats_.sections_with_data = segments_.size();
}

void SolverCore::on_chunk(const fleet::Pass& chunk) {
  if (const std::string reason = validate_chunk_size(chunk, settings_.limits); !reason.empty()) {
    // Rejected before it is copied or queued; not stored (a resend is judged again the same way).
    spdlog::warn("pass {}: chunk {} rejected: {}", chunk.pass_id().substr(0, 256), chunk.chunk_index(), reason);
    {
      std::lock_guard lk(mu_);
      ++stats_.chunks_received;
      ++stats_.chunks_oversized;
      ++stats_.passes_rejected;
    }
    ack(chunk.pass_id(), chunk.vehicle_id(), false, reason);
    return;
  }
  const std::size_t bytes = chunk_payload_bytes(chunk);
  {
    // Back-pressure instead of an unbounded queue: this listener waits, the reader's
    // keep-all history fills and reliable flow control holds the agents' writers.
    std::unique_lock lk(mu_);
    cv_.wait(lk, [&] { return stop_ || chunks_.empty() || queued_bytes_ + bytes <= settings_.max_queued_bytes; });
    if (stop_) return;
    chunks_.push_back(chunk);
    queued_bytes_ += bytes;
    ++stats_.chunks_received;
  }
  cv_.notify_all();
}

void SolverCore::reply_error(const fleet::Query& q, QueryStatus status, const std::string& error) {
  if (out_.reply) out_.reply(make_reply(q, status, error));
}

void SolverCore::on_query(const fleet::Query& q) {
  if (responder_of(q.kind()) != QueryResponder::kFleetSolver) return;  // the profile store's
  const std::string section_id = argument(q, query_arg::kSectionId).value_or("");
  if (section_id.empty()) return reply_error(q, QueryStatus::kBadRequest, "resolve: argument section_id missing");
  if (!net_.find_section(section_id))
    return reply_error(q, QueryStatus::kNotFound, "resolve: unknown section " + section_id);
  std::size_t pending = 0;
  {
    std::lock_guard lk(mu_);
    pending = requests_.size();
    if (pending < settings_.max_pending_resolves) requests_.push_back({section_id, q});
    else ++stats_.resolves_refused;
  }
  if (pending >= settings_.max_pending_resolves) {
    spdlog::warn("resolve {} from {}: refused, {} resolves pending", section_id, q.client_id().substr(0, 256), pending);
    return reply_error(q, QueryStatus::kInternalError,
                       "resolve: busy, " + std::to_string(pending) + " resolves pending (max_pending_resolves); ask later");
  }
  cv_.notify_all();
}

void SolverCore::ack(const std::string& pass_id, const std::string& vehicle_id, bool accepted,
                     const std::string& reason) {
  fleet::PassAck a;
  a.pass_id(pass_id);
  a.vehicle_id(vehicle_id);
  a.accepted(accepted);
  a.reason(reason);
  a.solver_id(settings_.solver_id);
  try {
    if (out_.ack) out_.ack(a);
  } catch (const std::exception& e) {  // e.g. a key Fast DDS cannot serialize: never take the thread down
    spdlog::error("ack of pass {}: {}", pass_id.substr(0, 256), e.what());
  }
}

void SolverCore::ingest_loop() {
  std::unique_lock lk(mu_);
  while (true) {
    cv_.wait_for(lk, std::chrono::seconds(5), [this] { return stop_ || !chunks_.empty(); });
    if (stop_) return;
    for (const auto& id : reassembler_.expire(Clock::now(), settings_.chunk_timeout)) {
      spdlog::warn("pass {}: incomplete after {} s, dropped (the agent resends it)", id.substr(0, 256),
                   settings_.chunk_timeout.count());
      ++stats_.partial_passes_expired;
    }
    stats_.partial_passes = reassembler_.pending();
    stats_.partial_bytes = reassembler_.pending_bytes();
    if (chunks_.empty()) continue;
    fleet::Pass chunk = std::move(chunks_.front());
    chunks_.pop_front();
    queued_bytes_ -= std::min(queued_bytes_, chunk_payload_bytes(chunk));
    cv_.notify_all();  // a listener may wait for queue space
    ingest_busy_ = true;
    lk.unlock();
    try {
      handle_chunk(chunk);
    } catch (const sqlite::Error& e) {
      // Storage trouble (disk full, read-only, I/O): the pass is not acked, so the agent
      // keeps it and resends it; health reports "degraded" until a write succeeds.
      spdlog::error("pass {}: not stored, not acked (the agent resends it): {}", chunk.pass_id(), e.what());
      std::lock_guard dl(mu_);
      ++stats_.storage_errors;
      degraded_ = true;
    } catch (const std::exception& e) {  // never crash on input
      spdlog::error("pass {}: {}", chunk.pass_id(), e.what());
      ack(chunk.pass_id(), chunk.vehicle_id(), false, std::string("internal error: ") + e.what());
    }
    lk.lock();
    stats_.partial_passes = reassembler_.pending();
    stats_.partial_bytes = reassembler_.pending_bytes();
    ingest_busy_ = false;
    cv_.notify_all();
  }
}

void SolverCore::handle_chunk(const fleet::Pass& chunk) {
  const std::string& id = chunk.pass_id();
  std::optional<PassReassembler::Complete> done;
  std::string reason;
  try {
    done = reassembler_.add(chunk);
  } catch (const PartialPassesFull& e) {  // a limit, not a verdict: no ack, the agent resends later
    spdlog::warn("pass {}: chunk {} refused: {}", id.substr(0, 256), chunk.chunk_index(), e.what());
    std::lock_guard lk(mu_);
    ++stats_.chunks_refused;
    return;
  } catch (const PassConvertError& e) {
    reason = std::string("chunk: ") + e.what();
  }
  if (!done && reason.empty()) return;  // waiting for more chunks

  // Seen before (the state DB, not memory: D24): the same content is acked again with the
  // stored verdict; other content under a known id is rejected and changes nothing (the
  // stored pass stays as it is). A rejected id is answered with its stored reason whatever comes.
  std::optional<SolverStateDb::StoredPass> known;
  {
    std::lock_guard dl(db_mu_);
    known = state_.find_pass(id);
  }
  if (known) {
    std::string conflict;
    if (known->accepted && !reason.empty()) {
      conflict = reason;
    } else if (known->accepted) {
      try {
        std::ostringstream os;
        write_pass_csv(os, from_dds(done->pass));
        if (os.str() != known->csv) conflict = "content differs from the accepted pass";
      } catch (const std::exception& e) {
        conflict = e.what();
      }
    }
    if (conflict.empty()) {
      {
        std::lock_guard lk(mu_);
        ++stats_.passes_duplicate;
      }
      ack(id, chunk.vehicle_id(), known->accepted, known->accepted ? "" : known->reason);
      return;
    }
    {
      std::lock_guard lk(mu_);
      ++stats_.passes_conflicting;
      ++stats_.passes_rejected;
    }
    const std::string why = "pass_id: reused (already accepted) with other content: " + conflict;
    spdlog::warn("pass {} rejected: {}", id.substr(0, 256), why);
    ack(id, chunk.vehicle_id(), false, why);
    return;
  }

  Pass pass;
  std::vector<PassSegment> segs;
  if (reason.empty()) {
    try {
      pass = from_dds(done->pass);
    } catch (const PassConvertError& e) {
      reason = e.what();
    }
  }
  if (reason.empty()) {
    std::lock_guard lk(mu_);
    reason = validate_pass(pass, settings_.limits, models_);
  }
  if (reason.empty()) {
    try {
      std::vector<std::string> warnings;
      segs = segment_pass(projector_, pass, config_, &warnings);
      for (const auto& w : warnings) spdlog::debug("{}", w);
      if (segs.empty()) reason = "map matching: the pass covers no section of the road network";
    } catch (const std::exception& e) {
      reason = std::string("map matching: ") + e.what();
    }
  }
  const bool accepted = reason.empty();
  if (!accepted) segs.clear();
  const std::size_t n_sections = segs.size();
  for (auto& s : segs) s.pass_id = id;
  // Persist first (the pass, its segments with their samples), ack after commit: an acked pass survives a crash.
  {
    SolverStateDb::StoredPass stored{id, chunk.vehicle_id(), chunk.model(), accepted, reason, {}};
    if (accepted) {
      std::ostringstream os;
      write_pass_csv(os, pass);
      stored.csv = os.str();
    }
    std::lock_guard dl(db_mu_);
    state_.record_pass(stored, unix_now_ns(), segs);
  }
  {
    std::lock_guard lk(mu_);
    degraded_ = false;
    ++stats_.passes_received;
    if (accepted) {
      ++stats_.passes_accepted;
      ++stats_.stored_passes;
      models_[pass.vehicle_id] = pass.model;
      for (const auto& s : segs) {
        dirty_[s.section_id] = Clock::now();
        waiting_.erase(s.section_id);
      }
      add_headers_locked(std::move(segs));
    } else {
      ++stats_.passes_rejected;
    }
  }
  cv_.notify_all();
  if (accepted)
    spdlog::info("pass {} accepted ({} samples, {} sections)", id, pass.size(), n_sections);
  else
    spdlog::warn("pass {} rejected: {}", id.substr(0, 256), reason);
  ack(id, chunk.vehicle_id(), accepted, reason);
}

std::size_t SolverCore::distinct_vehicles_locked(const std::string& section_id) const {
  auto it = segments_.find(section_id);
  if (it == segments_.end()) return 0;
  std::set<std::string> v;
  for (const auto& s : it->second) v.insert(s.vehicle_id);
  return v.size();
}

bool SolverCore::solvable_locked(const std::string& section_id) const {
  auto it = segments_.find(section_id);
  if (it == segments_.end() || it->second.empty()) return false;
  std::lock_guard bl(book_mu_);
  return decide_section_eligibility(it->second, book_, config_).path != SolvePath::not_enough;
}

void SolverCore::solve_loop() {
  std::unique_lock lk(mu_);
  const auto debounce = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(settings_.debounce_s));
  while (true) {
    if (stop_) return;
    std::optional<Request> job;
    if (const auto now = Clock::now(); now < sync_until_) {  // the store's revisions first
      cv_.wait_until(lk, sync_until_);
      continue;
    }
    if (!sync_checked_) {
      sync_checked_ = true;
      // The store is there (it sent sections) but lacks some we solved before a restart:
      // those solves never reached it; solve them again.
      if (!seen_.empty())
        for (auto& [sid, rev] : revisions_)
          if (rev > 0 && !seen_.count(sid) && !published_.count(sid) && segments_.count(sid)) {
            spdlog::warn("section {}: revision {} is not in the store, solving it again", sid, rev);
            rev = 0;
            dirty_[sid] = Clock::now() - std::chrono::hours(1);
            ++stats_.revision_conflicts;
          }
    }
    if (!requests_.empty()) {
      job = std::move(requests_.front());
      requests_.pop_front();
    } else {
      const auto now = Clock::now();
      auto next_due = Clock::time_point::max();
      std::string best;
      std::size_t best_n = 0;
      for (auto it = dirty_.begin(); it != dirty_.end();) {
        if (settings_.owns_section && !settings_.owns_section(it->first)) {  // another solver's (D26)
          foreign_.insert(it->first);
          it = dirty_.erase(it);
          continue;
        }
        const auto due = it->second + debounce;
        if (due > now) {
          next_due = std::min(next_due, due);
          ++it;
          continue;
        }
        if (!solvable_locked(it->first)) {
          waiting_.insert(it->first);
          it = dirty_.erase(it);
          continue;
        }
        const std::size_t n = distinct_vehicles_locked(it->first);
        if (best.empty() || n > best_n) best = it->first, best_n = n;
        ++it;
      }
      if (!best.empty()) {
        dirty_.erase(best);
        job = Request{best, std::nullopt};
      } else {
        cv_.notify_all();  // maybe idle now
        if (next_due == Clock::time_point::max())
          cv_.wait(lk, [this] { return stop_ || !requests_.empty() || !dirty_.empty(); });
        else
          cv_.wait_until(lk, next_due);
        continue;
      }
    }
    solve_busy_ = true;
    lk.unlock();
    try {
      solve_one(*job);
    } catch (const sqlite::Error& e) {  // not recorded, not published: tried again later
      spdlog::error("section {}: solve not stored (tried again in 10 s): {}", job->section_id, e.what());
      if (job->query) reply_error(*job->query, QueryStatus::kInternalError, e.what());
      std::lock_guard dl(mu_);
      ++stats_.storage_errors;
      degraded_ = true;
      dirty_[job->section_id] = Clock::now() + std::chrono::seconds(10);
    } catch (const std::exception& e) {
      spdlog::error("section {}: solve failed: {}", job->section_id, e.what());
      if (job->query) reply_error(*job->query, QueryStatus::kInternalError, e.what());
    }
    lk.lock();
    solve_busy_ = false;
    cv_.notify_all();
  }
}

void SolverCore::solve_one(const Request& req) {
  const auto section = net_.find_section(req.section_id);
  if (!section) {
    if (req.query) reply_error(*req.query, QueryStatus::kNotFound, "unknown section " + req.section_id);
    return;
  }
  std::vector<PassSegment> segs;
  {
    std::lock_guard lk(mu_);
    if (auto it = segments_.find(req.section_id); it != segments_.end()) segs = it->second;
  }
  segs = select_section_passes(std::move(segs), settings_.pass_window_days, settings_.max_section_passes);
  std::string digest;
  if (!segs.empty()) {  // the samples of the passes used, from the state DB (D24)
    std::vector<std::string> ids;
    for (const auto& s : segs) ids.push_back(s.pass_id);
    digest = pass_set_digest(ids);
    if (!req.query) {  // taken over from another solver that published these passes already (D26)
      std::lock_guard lk(mu_);
      if (const auto it = solved_elsewhere_.find(req.section_id);
          it != solved_elsewhere_.end() && it->second.second == digest) {
        spdlog::info("section {}: another fleet-solver published it from the same {} passes; not solved again",
                     req.section_id, ids.size());
        return;
      }
    }
    std::lock_guard dl(db_mu_);
    segs = state_.load_segments(req.section_id, ids);
  }
  if (segs.empty()) {
    if (req.query) reply_error(*req.query, QueryStatus::kNotFound, "section " + req.section_id + ": no passes");
    return;
  }
  SectionResult result;
  std::vector<VehicleCalibration> updated;
  {
    // Solve against a copy: the book is locked only to copy it and to merge the estimates.
    CalibrationBook book;
    {
      std::lock_guard bl(book_mu_);
      book = book_;
    }
    result = solve_section(*section, segs, book, config_);
    std::lock_guard bl(book_mu_);
    updated = merge_calibrations(book_, result.calibrations);
  }
  const std::int64_t now_ns = unix_now_ns();
  std::uint32_t revision = 0;
  std::vector<fleet::VehicleCalibration> cal_out;
  {
    std::lock_guard lk(mu_);
    ++stats_.solves;
    stats_.solve_seconds_total += result.solve_seconds;
    if (result.has_profile()) {
      revision = ++revisions_[req.section_id];
      published_[req.section_id] = {revision, now_ns};
      ++stats_.sections_solved;
    }
    for (const auto& c : updated) {
      cal_out.push_back(to_dds(c, ++calibration_revisions_[c.vehicle_id], now_ns));
      published_calibrations_[c.vehicle_id] = {cal_out.back().revision(), now_ns};
    }
  }
  {
    std::vector<SolverStateDb::StoredCalibration> stored;
    for (const auto& c : cal_out)
      stored.push_back({c.vehicle_id(), c.model(), c.parameters(), c.n_sections(), c.objective(), c.revision()});
    std::lock_guard dl(db_mu_);
    bool still_dirty = false;
    {
      std::lock_guard lk(mu_);
      still_dirty = dirty_.count(req.section_id) > 0;
    }
    state_.record_solve({req.section_id, revision, still_dirty, to_string(result.status), result.iri_m_per_km, result.n_passes,
                         result.n_vehicles, now_ns},
                        stored);
    std::lock_guard lk(mu_);
    degraded_ = false;
  }
  if (result.has_profile()) {
    spdlog::info("section {}: {} ({} passes, {} vehicles), IRI {:.2f} m/km, class {}, revision {}, {:.2f} s, passes {}",
                 req.section_id, to_string(result.status), result.n_passes, result.n_vehicles, result.iri_m_per_km,
                 to_string(result.iso_class), revision, result.solve_seconds, digest);
    fleet::SectionProfile profile = to_dds(result, revision, now_ns);
    profile.passes_digest(digest);
    if (out_.profile) out_.profile(profile);
    if (req.query) {
      fleet::QueryReply r = make_reply(*req.query, QueryStatus::kOk);
      r.profiles({profile});
      if (out_.reply) out_.reply(r);
    }
  } else {
    spdlog::info("section {}: {} {}", req.section_id, to_string(result.status), result.message);
    if (req.query)
      reply_error(*req.query, QueryStatus::kNotFound,
                  std::string(to_string(result.status)) + (result.message.empty() ? "" : ": " + result.message));
  }
  for (const auto& c : cal_out)
    if (out_.calibration) out_.calibration(c);
  if (!cal_out.empty()) {  // newly calibrated vehicles may make waiting sections solvable (fast path)
    std::lock_guard lk(mu_);
    for (const auto& s : waiting_) dirty_.emplace(s, Clock::now() - std::chrono::hours(1));
    waiting_.clear();
  }
}

void SolverCore::publish_calibrations() {
  std::vector<fleet::VehicleCalibration> out;
  {
    std::lock_guard lk(mu_);
    std::lock_guard bl(book_mu_);
    for (const auto& c : book_.all())
      out.push_back(to_dds(c, calibration_revisions_[c.vehicle_id], unix_now_ns()));
  }
  for (const auto& c : out)
    if (out_.calibration) out_.calibration(c);
}

void SolverCore::on_profile_seen(const fleet::SectionProfile& p) {
  const std::string& sid = p.section_id();
  const Stamp stamp{p.revision(), p.updated_unix_ns()};
  std::uint32_t raise_to = 0;
  {
    std::lock_guard lk(mu_);
    const auto pub = published_.find(sid);
    if (pub != published_.end() && pub->second == stamp) return;  // our own sample
    const bool first_seen = seen_.insert(sid).second;
    // Another solver's solve (the store's republication carries no digest): not ours to repeat
    // (D26). The newest revision's digest counts (samples of different writers may cross).
    if (settings_.owns_section && !p.passes_digest().empty()) {  // only when solvers share (alone: no other)
      auto& [rev, digest] = solved_elsewhere_[sid];
      if (stamp.first >= rev) rev = stamp.first, digest = p.passes_digest();
    }
    std::uint32_t& own = revisions_[sid];
    bool solve_again = false;
    if (pub != published_.end()) {
      // Another solve at or above the one we published: ours was ignored as stale (our
      // revisions restarted, e.g. a lost state DB). Below it: an older state, ignored.
      if (stamp.first >= pub->second.first) {
        own = std::max(own, stamp.first);
        raise_to = own;
        solve_again = true;
        spdlog::warn("section {}: the store has revision {}, ours {} did not reach it; solving again", sid, stamp.first,
                     pub->second.first);
      }
    } else if (stamp.first > own) {
      own = stamp.first;
      raise_to = own;
      ++stats_.revisions_learned;
      spdlog::info("section {}: revision {} learned from fleet/section_profiles", sid, own);
    } else if (stamp.first < own && first_seen && segments_.count(sid)) {
      // Our last solve before a restart never reached the store: again, above its revision.
      spdlog::warn("section {}: the store has revision {}, our revision {} never reached it; solving again", sid,
                   stamp.first, own);
      own = stamp.first;
      solve_again = true;
    }
    if (solve_again) {
      ++stats_.revision_conflicts;
      if (segments_.count(sid)) dirty_[sid] = Clock::now() - std::chrono::hours(1);
    }
  }
  cv_.notify_all();
  if (raise_to > 0) {
    try {
      std::lock_guard dl(db_mu_);
      state_.raise_revision(sid, raise_to);
    } catch (const std::exception& e) {  // kept in memory; the store's state teaches it again after a restart
      spdlog::error("section {}: learned revision not stored: {}", sid, e.what());
    }
  }
}

void SolverCore::on_calibration_seen(const fleet::VehicleCalibration& c) {
  const std::string& vid = c.vehicle_id();
  const Stamp stamp{c.revision(), c.updated_unix_ns()};
  std::optional<fleet::VehicleCalibration> again;
  bool adopt = false;
  {
    std::lock_guard lk(mu_);
    const auto pub = published_calibrations_.find(vid);
    if (pub != published_calibrations_.end() && pub->second == stamp) return;  // our own sample
    std::uint32_t& own = calibration_revisions_[vid];
    if (settings_.owns_section) {
      // Several solvers (D26): any solver may calibrate a vehicle. The newest (revision, time)
      // wins on every solver alike, and is taken into the book; no republication (two solvers
      // would outbid each other for ever).
      const bool newer = pub == published_calibrations_.end() ? stamp.first > own : stamp > pub->second;
      if (newer && stamp.first >= own) {
        own = stamp.first;
        ++stats_.revisions_learned;
        adopt = true;
      }
    } else if (pub != published_calibrations_.end() && stamp.first >= pub->second.first) {
      // Ours was ignored as stale: publish the book's calibration again above the store's.
      own = std::max(own, stamp.first) + 1;
      std::lock_guard bl(book_mu_);
      if (const auto* k = book_.find(vid)) {
        const std::int64_t now_ns = unix_now_ns();
        again = to_dds(*k, own, now_ns);
        published_calibrations_[vid] = {own, now_ns};
        ++stats_.revision_conflicts;
      }
    } else if (stamp.first > own) {
      own = stamp.first;
      ++stats_.revisions_learned;
    }
    if (adopt) {
      // Another solver's newer calibration: into the book, as if solved here, so that the
      // sections solved here use it (D26). Operator-known vehicles stay.
      std::lock_guard bl(book_mu_);
      const auto* k = book_.find(vid);
      if (!k || !k->known) {
        try {
          book_.set(from_dds(c));
          if (const auto model = parse_vehicle_model(c.model())) models_[vid] = *model;
          for (const auto& s : waiting_) dirty_.emplace(s, Clock::now() - std::chrono::hours(1));
          waiting_.clear();
        } catch (const std::exception& e) {
          spdlog::warn("calibration of {} from fleet/vehicle_calibrations not taken: {}", vid, e.what());
        }
      }
    }
  }
  cv_.notify_all();
  if (again && out_.calibration) out_.calibration(*again);
}

void SolverCore::on_share_changed() {
  {
    std::lock_guard lk(mu_);
    for (const auto& s : foreign_) dirty_.emplace(s, Clock::now() - std::chrono::hours(1));
    foreign_.clear();
  }
  cv_.notify_all();
}

bool SolverCore::degraded() const {
  std::lock_guard lk(mu_);
  return degraded_;
}

bool SolverCore::wait_idle(std::chrono::milliseconds timeout) {
  std::unique_lock lk(mu_);
  return cv_.wait_for(lk, timeout, [this] {
    return chunks_.empty() && !ingest_busy_ && !solve_busy_ && requests_.empty() && dirty_.empty();
  });
}

SolverStats SolverCore::stats() const {
  std::lock_guard lk(mu_);
  SolverStats s = stats_;
  s.queued_bytes = queued_bytes_;
  s.queue_length = chunks_.size() + dirty_.size() + requests_.size() + (ingest_busy_ ? 1 : 0) + (solve_busy_ ? 1 : 0);
  return s;
}

std::vector<std::pair<std::string, double>> SolverStats::health_counters() const {
  const auto d = [](auto n) { return static_cast<double>(n); };
  return {{"passes_received", d(passes_received)},       {"passes_accepted", d(passes_accepted)},
          {"passes_rejected", d(passes_rejected)},       {"passes_duplicate", d(passes_duplicate)},
          {"chunks_received", d(chunks_received)},       {"sections_solved", d(sections_solved)},
          {"sections_with_data", d(sections_with_data)}, {"solve_seconds_total", solve_seconds_total},
          {"queue_length", d(queue_length)},             {"partial_passes", d(partial_passes)},
          {"chunks_oversized", d(chunks_oversized)},     {"chunks_refused", d(chunks_refused)},
          {"partial_passes_expired", d(partial_passes_expired)}, {"passes_conflicting", d(passes_conflicting)},
          {"resolves_refused", d(resolves_refused)},     {"partial_bytes", d(partial_bytes)},
          {"queued_bytes", d(queued_bytes)},
          {"revisions_learned", d(revisions_learned)},   {"revision_conflicts", d(revision_conflicts)},
          {"storage_errors", d(storage_errors)},         {"segments_in_window", d(segments_in_window)}};
}

}  // namespace roadfleet::services
