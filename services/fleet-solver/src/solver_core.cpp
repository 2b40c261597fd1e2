#include "roadfleet/fleet_solver/solver_core.h"

#include "roadfleet/fleet_solver/pass_body.h"
#include "roadfleet/fleet_solver/section_passes.h"
#include "roadfleet/fleet_solver/section_share.h"

#include <algorithm>
#include <sstream>

#include <spdlog/spdlog.h>

#include "roadfleet/passfile/pass_csv.h"
#include "roadfleet/pipeline/section_eligibility.h"
#include "roadfleet/pipeline/known_vehicles.h"
#include "roadfleet/pipeline/wheelbase.h"
#include "roadfleet/signal/statistics.h"
#include "roadfleet/services/section_result_convert.h"
#include "roadfleet/services/service_main.h"
#include "roadfleet/sqlite/database.h"

namespace roadfleet::services {
namespace {
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A batch whose segments could not be stored (disk full, I/O) is stored again this much later.
constexpr std::chrono::seconds kSegmentsRetry{2};

}  // namespace

std::size_t solver_threads(const SolverSettings& s) {
  return s.solve_threads ? s.solve_threads : std::max(1u, std::thread::hardware_concurrency());
}

namespace {

/// A stored accepted pass's samples: its body (schema 3) or, in an older file, its text.
Pass stored_pass_samples(const SolverStateDb::StoredPass& stored) {
  if (!stored.body.empty()) return from_dds(decode_pass_body(stored.body));
  std::istringstream in(stored.csv);
  return parse_pass_csv(in, "state:" + stored.pass_id);
}

/// Empty when `complete` has the content of the stored accepted pass, else why not.
std::string content_difference(const SolverStateDb::StoredPass& known, const fleet::Pass& complete) {
  static const std::string kDiffers = "content differs from the accepted pass";
  try {
    if (!known.body.empty()) return encode_pass_body(complete) == known.body ? "" : kDiffers;
    std::ostringstream os;  // a row of a file older than schema 3: compared as fleet-pass/1 text
    write_pass_csv(os, from_dds(complete));
    return os.str() == known.csv ? "" : kDiffers;
  } catch (const std::exception& e) {
    return e.what();
  }
}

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
      book_(make_calibration_book(config_)),
      pool_(solver_threads(settings_) - 1) {
  settings_.limits.min_fixes = std::max(settings_.limits.min_fixes, config_.map_matching.min_fixes);
  add_known_vehicles(known_vehicles, book_, config_);  // calibrations and wheelbases, as fleetctl solve
  for (const Vehicle& v : known_vehicles) models_[v.vehicle_id] = v.model();
  restore();
  sync_until_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(std::max(0.0, settings_.revision_sync_s)));
  ingest_thread_ = std::thread([this] { ingest_loop(); });
  match_thread_ = std::thread([this] { match_loop(); });
  for (std::size_t i = 0; i < solver_threads(settings_); ++i) solve_threads_.emplace_back([this] { solve_loop(); });
}

SolverCore::~SolverCore() {
  {
    std::lock_guard lk(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  ingest_thread_.join();
  match_thread_.join();
  for (auto& t : solve_threads_) t.join();
}

void SolverCore::restore() {
  // Passes acked but stopped before their map matching was stored, and those of a file of
  // schema 1 (or one whose segments are missing): segmented once and stored. The first
  // kind's sections never saw them: they become dirty.
  std::size_t n_backfilled = 0;
  const std::vector<std::string> never_matched = state_.passes_never_matched();
  for (const auto& id : state_.passes_without_segments()) {
    const auto stored = state_.find_pass(id);
    if (!stored || !stored->accepted) continue;
    try {
      auto segs = segment_pass(projector_, stored_pass_samples(*stored), config_);
      for (auto& s : segs) s.pass_id = id;
      if (std::find(never_matched.begin(), never_matched.end(), id) == never_matched.end())
        state_.add_segments(segs);
      else
        state_.record_segments(segs, segs.empty() ? std::vector<std::string>{id} : std::vector<std::string>{});
      ++n_backfilled;
    } catch (const sqlite::Error&) {
      throw;  // the file cannot be written: the service cannot start
    } catch (const std::exception& e) {
      spdlog::error("state: stored pass {} cannot be restored: {}", id, e.what());
    }
  }
  for (const auto& w : state_.vehicle_wheelbases()) corrected_wheelbases_[w.vehicle_id] = w;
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
    cv_.wait(lk, [&] {
      return stop_ || (chunks_.empty() && matching_bytes_ == 0) ||
             queued_bytes_ + matching_bytes_ + bytes <= settings_.max_queued_bytes;
    });
    if (stop_) return;
    chunks_.push_back(chunk);
    queued_bytes_ += bytes;
    ingest_idle_since_.reset();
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
    if (chunks_.empty()) {
      note_ingest_idle_locked();
      continue;
    }
    // Everything queued is one batch (at most max_batch_passes chunks): its passes are
    // prepared on the pool, stored in one transaction, then acked. The chunks stay counted
    // in queued_bytes_ until then, so the listeners' back-pressure holds meanwhile.
    std::vector<fleet::Pass> batch;
    std::size_t batch_bytes = 0;
    while (!chunks_.empty() && batch.size() < settings_.max_batch_passes) {
      batch_bytes += chunk_payload_bytes(chunks_.front());
      batch.push_back(std::move(chunks_.front()));
      chunks_.pop_front();
    }
    ingest_busy_ = true;
    ingest_idle_since_.reset();
    lk.unlock();
    handle_chunks(batch);
    batch.clear();
    lk.lock();
    queued_bytes_ -= std::min(queued_bytes_, batch_bytes);
    stats_.partial_passes = reassembler_.pending();
    stats_.partial_bytes = reassembler_.pending_bytes();
    ingest_busy_ = false;
    if (chunks_.empty()) note_ingest_idle_locked();
    cv_.notify_all();  // listeners waiting for queue space, solves waiting for the ingest to go quiet
  }
}

void SolverCore::note_ingest_idle_locked() {
  if (!ingest_idle_since_ && stats_.partial_passes == 0 && matching_.empty() && !matching_busy_)
    ingest_idle_since_ = Clock::now();
}

// One complete pass of a batch, from the DDS sample to its verdict and what is stored.
struct SolverCore::Incoming {
  std::string id, vehicle_id, model;
  fleet::Pass dds;
  Pass pass;
  std::string reason;  // empty: accepted so far
  std::vector<PassSegment> segs;
  std::string body;       // pass_body.h: what is stored
  std::size_t bytes = 0;  // chunk_payload_bytes of the complete pass (back-pressure while it waits for matching)
  std::size_t n_sections = 0;
  bool matched = false;   // segs (or reason) set by prepare
  double convert_s = 0, match_s = 0, encode_s = 0;
};

void SolverCore::match_loop() {
  std::unique_lock lk(mu_);
  while (true) {
    cv_.wait(lk, [this] { return stop_ || !matching_.empty(); });
    if (stop_) return;  // what is left is committed: matched on the next start (restore)
    // Every batch committed meanwhile, in commit order, as one: the pool gets them all at
    // once (a batch of one pass would leave the other threads idle).
    std::vector<Incoming> batch = std::move(matching_.front());
    matching_.pop_front();
    for (; !matching_.empty(); matching_.pop_front())
      std::move(matching_.front().begin(), matching_.front().end(), std::back_inserter(batch));
    matching_busy_ = true;
    lk.unlock();
    const bool stored = match(batch);
    lk.lock();
    matching_busy_ = false;
    if (!stored) {  // storage trouble: the same batch first again, after a pause
      matching_.push_front(std::move(batch));
      cv_.wait_for(lk, kSegmentsRetry, [this] { return stop_; });
      continue;
    }
    for (const auto& in : batch) matching_bytes_ -= std::min(matching_bytes_, in.bytes);
    if (chunks_.empty() && !ingest_busy_) note_ingest_idle_locked();
    cv_.notify_all();  // listeners waiting for queue space, solves waiting for the ingest to go quiet
  }
}

void SolverCore::handle_chunks(std::vector<fleet::Pass>& chunks) {
  std::vector<Incoming> batch;
  std::set<std::string> ids;
  for (auto& chunk : chunks) {
    try {
      if (ids.count(chunk.pass_id())) {  // the same id twice in a batch: the first is stored before the second is judged
        store_and_ack(batch);
        batch.clear();
        ids.clear();
      }
      if (auto in = take_chunk(chunk)) {
        ids.insert(in->id);
        batch.push_back(std::move(*in));
      }
    } catch (const sqlite::Error& e) {  // the state DB cannot be read: not acked, the agent resends
      spdlog::error("pass {}: not stored, not acked (the agent resends it): {}", chunk.pass_id().substr(0, 256),
                    e.what());
      std::lock_guard lk(mu_);
      ++stats_.storage_errors;
      degraded_ = true;
    } catch (const std::exception& e) {  // never crash on input
      spdlog::error("pass {}: {}", chunk.pass_id().substr(0, 256), e.what());
      ack(chunk.pass_id(), chunk.vehicle_id(), false, std::string("internal error: ") + e.what());
    }
  }
  store_and_ack(batch);
}

std::optional<SolverCore::Incoming> SolverCore::take_chunk(const fleet::Pass& chunk) {
  const std::string& id = chunk.pass_id();
  const auto t0 = Clock::now();
  std::optional<PassReassembler::Complete> done;
  std::string reason;
  try {
    done = reassembler_.add(chunk);
  } catch (const PartialPassesFull& e) {  // a limit, not a verdict: no ack, the agent resends later
    spdlog::warn("pass {}: chunk {} refused: {}", id.substr(0, 256), chunk.chunk_index(), e.what());
    std::lock_guard lk(mu_);
    ++stats_.chunks_refused;
    return std::nullopt;
  } catch (const PassConvertError& e) {
    reason = std::string("chunk: ") + e.what();
  }
  if (!done && reason.empty()) return std::nullopt;  // waiting for more chunks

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
    if (known->accepted) conflict = reason.empty() ? content_difference(*known, done->pass) : reason;
    if (conflict.empty()) {
      {
        std::lock_guard lk(mu_);
        ++stats_.passes_duplicate;
      }
      ack(id, chunk.vehicle_id(), known->accepted, known->accepted ? "" : known->reason);
      return std::nullopt;
    }
    {
      std::lock_guard lk(mu_);
      ++stats_.passes_conflicting;
      ++stats_.passes_rejected;
    }
    const std::string why = "pass_id: reused (already accepted) with other content: " + conflict;
    spdlog::warn("pass {} rejected: {}", id.substr(0, 256), why);
    ack(id, chunk.vehicle_id(), false, why);
    return std::nullopt;
  }
  Incoming in;
  in.id = id;
  in.vehicle_id = chunk.vehicle_id();
  in.model = chunk.model();
  in.reason = reason;
  if (in.reason.empty()) {
    try {
      in.pass = from_dds(done->pass);
    } catch (const PassConvertError& e) {
      in.reason = e.what();
    }
  }
  if (in.reason.empty()) {
    // In arrival order, with the models of the batch's earlier passes (store_and_ack puts
    // back what a pass that is not stored set).
    std::lock_guard lk(mu_);
    in.reason = validate_pass(in.pass, settings_.limits, models_);
    if (in.reason.empty()) {
      batch_models_.try_emplace(in.pass.vehicle_id, find_model_locked(in.pass.vehicle_id));
      models_[in.pass.vehicle_id] = in.pass.model;
    }
  }
  if (in.reason.empty() && !near_network(in.pass))
    in.reason = fmt::format("map matching: fewer than map_matching.min_fixes ({}) GPS fixes within "
                            "map_matching.max_lateral_m ({:g} m) of a road",
                            config_.map_matching.min_fixes, config_.map_matching.max_lateral_m);
  in.convert_s = seconds_since(t0);
  if (in.reason.empty()) {
    const auto t1 = Clock::now();
    in.body = encode_pass_body(done->pass);
    in.bytes = chunk_payload_bytes(done->pass);
    in.encode_s = seconds_since(t1);
  }
  return in;
}

bool SolverCore::near_network(const Pass& pass) const {
  // Map matching needs min_fixes fixes within max_lateral_m of a road; with fewer it finds
  // no section. Checked before the ack (matching comes after it), so that such a pass is
  // still rejected; one that is near a road but covers no section is found out only later.
  const auto& o = config_.map_matching;
  std::size_t near = 0;
  for (const GpsFix& f : pass.fixes)
    if (projector_.nearest({f.lat_deg, f.lon_deg}, o.max_lateral_m) && ++near >= o.min_fixes) return true;
  return false;
}

std::optional<VehicleModel> SolverCore::find_model_locked(const std::string& vehicle_id) const {
  const auto it = models_.find(vehicle_id);
  return it == models_.end() ? std::nullopt : std::optional<VehicleModel>(it->second);
}

std::optional<PipelineConfig> SolverCore::config_for_pass(const Pass& pass) {
  // segment_pass estimates the wheelbase of a pass whose wheelbase is given (vehicles.yaml,
  // pipeline config, pass header: wheelbase.h 1-3) only to warn when they disagree; the
  // estimate costs most of the matching and is never used. Once per vehicle and given
  // value is enough: later passes get it as the vehicle's estimate too, which stops the
  // estimate and changes nothing else (a given wheelbase comes first). A vehicle whose
  // wheelbase the fleet's check corrected (D37) is placed with that, not estimated again.
  if (pass.model != VehicleModel::half_car || !config_.wheelbase_estimate.enabled) return std::nullopt;
  const WheelbaseChoice given = resolve_wheelbase(config_, pass);
  double wheelbase_m = given.wheelbase_m;
  {
    std::lock_guard lk(mu_);
    if (is_given(given.source)) {
      if (wheelbases_checked_.emplace(pass.vehicle_id, given.wheelbase_m).second) return std::nullopt;  // this pass checks it
    } else {
      const auto it = corrected_wheelbases_.find(pass.vehicle_id);
      if (it == corrected_wheelbases_.end()) return std::nullopt;
      wheelbase_m = it->second.wheelbase_m;
    }
  }
  PipelineConfig c = config_;
  c.estimated_wheelbase_m[pass.vehicle_id] = wheelbase_m;
  return c;
}

void SolverCore::check_wheelbases(const Section& section, CalibrationBook& book, std::vector<PassSegment>& segs) {
  // The fleet's wheelbase check (pipeline/fleet_wheelbase.h, D37) as `fleetctl solve` runs
  // it before its solves, here one section at a time: each solve measures the section's
  // uncalibrated half-cars against the others and adds that to what earlier solves
  // measured; a vehicle whose measurements agree on a correction that applies is placed
  // with it from then on, until measurements at it confirm it or put it back. A change beyond
  // fleet_resolve_correction also has the vehicle's other sections solved again and its
  // estimates so far (made with the old wheelbase) dropped from the book; a smaller one is
  // not worth solving them again for, and they take it at their next solve. A vehicle the
  // fleet confirms as placed keeps that wheelbase too (its later passes skip the estimate).
  const WheelbaseEstimateOptions& o = config_.wheelbase_estimate;
  std::map<std::string, std::vector<double>> placed;  // vehicles to measure: their segments' wheelbases
  {
    std::lock_guard lk(mu_);
    for (PassSegment& s : segs) {
      if (s.model != VehicleModel::half_car || s.wheelbase_given) continue;
      const auto it = corrected_wheelbases_.find(s.vehicle_id);
      if (it != corrected_wheelbases_.end()) s.wheelbase_m = it->second.wheelbase_m;
      // Uncalibrated vehicles not checked yet, and every vehicle awaiting confirmation
      // (calibrated since its correction, perhaps: a put-back drops that calibration).
      const int state = it == corrected_wheelbases_.end() ? 0 : it->second.state;
      if ((state == 0 && !book.is_calibrated(s.vehicle_id)) || state == 1) placed[s.vehicle_id].push_back(s.wheelbase_m);
    }
  }
  if (!o.enabled || !o.fleet_check || placed.empty()) return;
  std::map<std::string, double> placement;
  for (const auto& [v, w] : placed) placement[v] = median(w);
  const double nominal = config_.consensus.half_car_initial.wheelbase_m();
  // Records this section's measurements of the vehicles in `at` and combines each vehicle's
  // over the sections measured at the same wheelbase.
  const auto record = [&](const std::map<std::string, double>& at, bool at_nominal_wheelbase) {
    const std::vector<MeasuredWheelbase> here = measure_wheelbases_in_section(section, segs, at, config_);
    std::map<std::string, FleetWheelbaseCorrection> out;
    std::lock_guard lk(mu_);
    for (const auto& [v, L] : at) {
      auto& entries = at_nominal_wheelbase ? wheelbase_ledger_[v].at_nominal : wheelbase_ledger_[v].at_placement;
      auto& entry = entries[section.section_id];
      entry.first = L;
      entry.second.clear();
      for (const MeasuredWheelbase& m : here)
        if (m.vehicle_id == v) entry.second.push_back(m);
      std::vector<MeasuredWheelbase> same;
      for (const auto& [sid, e] : entries)
        if (std::abs(e.first - L) < 1e-9) same.insert(same.end(), e.second.begin(), e.second.end());
      out[v] = combine_wheelbase_measurements(v, placement.at(v), L, same, o);
    }
    return out;
  };
  std::map<std::string, FleetWheelbaseCorrection> found = record(placement, false);
  std::map<std::string, double> again;
  for (const auto& [v, c] : found)
    if (!c.valid() && std::abs(placement.at(v) - nominal) > o.fleet_agreement_m) again[v] = nominal;
  if (!again.empty())
    for (auto& [v, c] : record(again, true)) found[v] = c;

  for (const auto& [v, c] : found) {
    // A first correction is pending until measurements at it (two lags or more) confirm
    // it or put the wheelbase back (confirm_correction); then the vehicle is done.
    SolverStateDb::StoredWheelbase w;
    {
      std::lock_guard lk(mu_);
      const auto it = corrected_wheelbases_.find(v);
      w = it == corrected_wheelbases_.end() ? SolverStateDb::StoredWheelbase{v, c.wheelbase_m, c.wheelbase_m, 0}
                                            : it->second;
    }
    const double from = w.wheelbase_m;
    if (w.state == 0) {
      if (!c.valid()) continue;
      w.previous_m = from;
      if (applies(c, o)) {
        w.wheelbase_m = c.wheelbase_m + c.correction_m;
        w.state = 1;
      } else {
        w.state = 2;  // confirmed as placed: later passes take it instead of their own estimate
      }
    } else {
      if (c.lags_used < 2) continue;
      const ConfirmedWheelbase k = confirm_correction(c, w.previous_m, o);
      w.wheelbase_m = k.wheelbase_m;
      w.state = 2;
      if (!k.confirmed)
        spdlog::info("vehicle {}: the fleet's correction to {:.2f} m not confirmed at it; back to {:.2f} m", v, from,
                     k.wheelbase_m);
    }
    const bool resolve = std::abs(w.wheelbase_m - from) > o.fleet_resolve_correction * from;
    std::vector<std::string> others;
    {
      std::lock_guard lk(mu_);
      corrected_wheelbases_[v] = w;
      wheelbase_ledger_.erase(v);  // measured at the old placement
      if (w.wheelbase_m != from) ++stats_.wheelbase_corrections;
      for (const auto& [sid, headers] : segments_)
        if (resolve && sid != section.section_id &&
            std::any_of(headers.begin(), headers.end(), [&](const PassSegment& h) { return h.vehicle_id == v; })) {
          others.push_back(sid);
          dirty_[sid] = Clock::now();
          dirty_since_.try_emplace(sid, Clock::now());
        }
    }
    cv_.notify_all();
    if (w.wheelbase_m != from)
      spdlog::info("vehicle {}: wheelbase {:.2f} -> {:.2f} m by the fleet's check ({}, {} of {} lags agree, section {}); "
                   "{} other section(s) to solve again",
                   v, from, w.wheelbase_m, w.state == 1 ? "corrected" : "confirmed or put back", c.lags_agreeing,
                   c.lags_used, section.section_id, others.size());
    for (PassSegment& s : segs)
      if (s.vehicle_id == v && !s.wheelbase_given) s.wheelbase_m = w.wheelbase_m;
    if (resolve) {
      book.forget(v);
      std::lock_guard bl(book_mu_);
      book_.forget(v);
    }
    try {
      std::lock_guard dl(db_mu_);
      state_.record_wheelbase_correction(w, resolve, others, unix_now_ns());
    } catch (const sqlite::Error& e) {
      spdlog::error("vehicle {}: checked wheelbase not stored (used until a restart): {}", v, e.what());
    }
  }
}

void SolverCore::prepare(Incoming& in) {
  // Map matching: the CPU-heavy part, on the pool (worker_pool.h).
  const auto t0 = Clock::now();
  try {
    std::vector<std::string> warnings;
    const std::optional<PipelineConfig> for_pass = config_for_pass(in.pass);
    in.segs = segment_pass(projector_, in.pass, for_pass ? *for_pass : config_, &warnings);
    for (const auto& w : warnings) spdlog::debug("{}", w);
    if (in.segs.empty()) in.reason = "map matching: the pass covers no section of the road network";
  } catch (const std::exception& e) {
    in.reason = std::string("map matching: ") + e.what();
  }
  in.match_s = seconds_since(t0);
  in.matched = true;
  if (!in.reason.empty()) in.segs.clear();
  for (auto& s : in.segs) s.pass_id = in.id;
  in.n_sections = in.segs.size();
}

void SolverCore::store_and_ack(std::vector<Incoming>& batch) {
  if (batch.empty()) return;
  // Persist first (the passes' bodies; one transaction for the batch), ack after commit:
  // an acked pass survives a crash. Map matching follows on the match thread.
  std::vector<SolverStateDb::PassRecord> records;
  records.reserve(batch.size());
  for (auto& in : batch) {
    SolverStateDb::StoredPass stored{in.id, in.vehicle_id, in.model, in.reason.empty(), in.reason, {}, {}};
    if (in.reason.empty()) stored.body = std::move(in.body);
    records.push_back({std::move(stored), {}});
  }
  double commit_s = 0;
  bool committed = false;
  try {
    std::lock_guard dl(db_mu_);
    const auto t0 = Clock::now();
    state_.record_passes(records, unix_now_ns());
    commit_s = seconds_since(t0);
    committed = true;
  } catch (const sqlite::Error& e) {
    // Storage trouble (disk full, read-only, I/O): the passes are not acked, so the agents
    // keep them and resend them; health reports "degraded" until a write succeeds.
    spdlog::error("{} passes (first {}): not stored, not acked (the agents resend them): {}", batch.size(),
                  batch.front().id.substr(0, 256), e.what());
  }
  {
    std::lock_guard lk(mu_);
    // The models validation assumed: those of the passes stored, else as before the batch.
    for (const auto& [vehicle, before] : batch_models_) {
      std::optional<VehicleModel> m = before;
      for (const auto& in : batch)
        if (committed && in.reason.empty() && in.pass.vehicle_id == vehicle) m = in.pass.model;
      if (m) models_[vehicle] = *m;
      else models_.erase(vehicle);
    }
    batch_models_.clear();
    if (!committed) {
      ++stats_.storage_errors;
      degraded_ = true;
      return;
    }
    degraded_ = false;
    ++stats_.commits;
    stats_.commit_seconds_total += commit_s;
    for (const Incoming& in : batch) {
      stats_.convert_seconds_total += in.convert_s;
      stats_.encode_seconds_total += in.encode_s;
      ++stats_.passes_received;
      ++(in.reason.empty() ? stats_.passes_accepted : stats_.passes_rejected);
      if (in.reason.empty()) ++stats_.stored_passes;
    }
  }
  for (const Incoming& in : batch) {
    if (in.reason.empty())
      spdlog::info("pass {} accepted ({} samples; convert {:.3f} s, encode {:.3f} s, commit {:.3f} s for {} passes)",
                   in.id, in.pass.size(), in.convert_s, in.encode_s, commit_s, batch.size());
    else
      spdlog::warn("pass {} rejected: {}", in.id.substr(0, 256), in.reason);
    ack(in.id, in.vehicle_id, in.reason.empty(), in.reason);
  }
  std::vector<Incoming> accepted;
  for (auto& in : batch)
    if (in.reason.empty()) accepted.push_back(std::move(in));
  if (accepted.empty()) return;
  {
    std::lock_guard lk(mu_);
    for (const auto& in : accepted) matching_bytes_ += in.bytes;
    matching_.push_back(std::move(accepted));
  }
  cv_.notify_all();
}

bool SolverCore::match(std::vector<Incoming>& batch) {
  {
    std::vector<std::function<void()>> tasks;
    for (auto& in : batch)
      if (!in.matched) tasks.emplace_back([this, &in] { prepare(in); });
    pool_.run_all(std::move(tasks));
  }
  // Copies: the batch keeps its segments until they are stored (a failed commit is retried).
  std::vector<PassSegment> segments;
  std::vector<std::string> unmatched;
  for (const auto& in : batch) {
    if (!in.reason.empty()) unmatched.push_back(in.id);
    segments.insert(segments.end(), in.segs.begin(), in.segs.end());
  }
  double commit_s = 0;
  try {
    std::lock_guard dl(db_mu_);
    const auto t0 = Clock::now();
    state_.record_segments(segments, unmatched);
    commit_s = seconds_since(t0);
  } catch (const sqlite::Error& e) {  // the passes are committed: their segments are stored later
    spdlog::error("{} passes (first {}): segments not stored (tried again in {} s): {}", batch.size(),
                  batch.front().id, kSegmentsRetry.count(), e.what());
    std::lock_guard lk(mu_);
    ++stats_.storage_errors;
    degraded_ = true;
    return false;
  }
  for (auto& in : batch) {
    if (!in.reason.empty())  // acked already: the pass stays accepted, it adds nothing
      spdlog::warn("pass {}: accepted, but {}", in.id, in.reason);
    in.segs.clear();
  }
  {
    std::lock_guard lk(mu_);
    degraded_ = false;
    ++stats_.commits;
    stats_.commit_seconds_total += commit_s;
    for (const Incoming& in : batch) stats_.match_seconds_total += in.match_s;
    for (const auto& s : segments) {
      dirty_[s.section_id] = Clock::now();
      dirty_since_.try_emplace(s.section_id, Clock::now());
      waiting_.erase(s.section_id);
    }
    add_headers_locked(std::move(segments));
  }
  for (const Incoming& in : batch)
    if (in.reason.empty())
      spdlog::info("pass {}: {} sections (match {:.3f} s, segments commit {:.3f} s for {} passes)", in.id,
                   in.n_sections, in.match_s, commit_s, batch.size());
  return true;
}

std::size_t SolverCore::distinct_vehicles_locked(const std::string& section_id) const {
  auto it = segments_.find(section_id);
  if (it == segments_.end()) return 0;
  std::set<std::string> v;
  for (const auto& s : it->second) v.insert(s.vehicle_id);
  return v.size();
}

SolverCore::Footprint SolverCore::footprint_locked(const std::string& section_id) const {
  Footprint f;
  auto it = segments_.find(section_id);
  if (it == segments_.end() || it->second.empty()) return f;
  std::lock_guard bl(book_mu_);
  const SectionEligibility el = decide_section_eligibility(it->second, book_, config_);
  f.solvable = el.path != SolvePath::not_enough;
  for (std::size_t v = 0; v < el.vehicle_ids.size(); ++v) {
    f.reads.insert(el.vehicle_ids[v]);
    // A consensus estimates its uncalibrated vehicles (merged into the book afterwards);
    // the fast path and calibrated vehicles change nothing in the book.
    if (el.path == SolvePath::consensus && !el.calibrated[v]) f.writes.insert(el.vehicle_ids[v]);
  }
  return f;
}

namespace {
bool intersects(const std::set<std::string>& a, const std::set<std::string>& b) {
  for (const auto& x : a)
    if (b.count(x)) return true;
  return false;
}
}  // namespace

bool SolverCore::Footprint::conflicts(const Footprint& o) const {
  return intersects(writes, o.reads) || intersects(o.writes, reads);
}

std::optional<SolverCore::Request> SolverCore::pick_locked(Clock::time_point now, Clock::time_point& next_due) {
  // Solves run in parallel only when the order between them cannot matter: a section is
  // taken when it shares no vehicle whose calibration one of them writes with any solve in
  // flight or any section passed over ahead of it (the one-thread order, most distinct
  // vehicles first; docs/decisions.md D25). The same section is never solved twice at once.
  Footprint ahead;
  const auto add = [&](const Footprint& f) {
    ahead.reads.insert(f.reads.begin(), f.reads.end());
    ahead.writes.insert(f.writes.begin(), f.writes.end());
  };
  for (const auto& [sid, f] : in_flight_) add(f);
  for (auto it = requests_.begin(); it != requests_.end(); ++it) {
    if (in_flight_.count(it->section_id)) continue;
    Footprint f = footprint_locked(it->section_id);
    if (f.conflicts(ahead)) {
      add(f);
      continue;
    }
    Request job = std::move(*it);
    requests_.erase(it);
    in_flight_.emplace(job.section_id, std::move(f));
    return job;
  }
  // Due: once the ingest has been quiet for debounce_idle_s (nothing queued or being
  // reassembled: no pass is about to change it, so the end of a campaign does not wait),
  // or debounce_s after the section's last new pass; while the ingest is busy, at the
  // latest debounce_max_s after it became dirty (a burst is solved once, after it; a
  // flood does not starve the solves).
  const auto seconds = [](double s) { return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); };
  const auto debounce = seconds(settings_.debounce_s), debounce_max = seconds(settings_.debounce_max_s);
  const auto idle_due =
      ingest_idle_since_ ? *ingest_idle_since_ + std::chrono::duration_cast<Clock::duration>(
                                                     std::chrono::duration<double>(settings_.debounce_idle_s))
                         : Clock::time_point::max();
  struct Due {
    bool overdue;  // dirty for more than debounce_max_s: first, so that a flood starves no section
    std::size_t vehicles;
    std::string section_id;
    Footprint footprint;
  };
  std::vector<Due> due;
  for (auto it = dirty_.begin(); it != dirty_.end();) {
    if (settings_.owns_section && !settings_.owns_section(it->first)) {  // another solver's (D26)
      foreign_.insert(it->first);
      dirty_since_.erase(it->first);
      it = dirty_.erase(it);
      continue;
    }
    auto at = std::min(it->second + debounce, idle_due);
    if (!ingest_idle_since_)
      if (const auto since = dirty_since_.find(it->first); since != dirty_since_.end())
        at = since->second + debounce_max;
    if (at > now) {
      next_due = std::min(next_due, at);
      ++it;
      continue;
    }
    if (const auto f = in_flight_.find(it->first); f != in_flight_.end()) {  // again after its solve
      ++it;
      continue;
    }
    Footprint f = footprint_locked(it->first);
    if (!f.solvable) {
      waiting_.insert(it->first);
      dirty_since_.erase(it->first);
      it = dirty_.erase(it);
      continue;
    }
    const auto since = dirty_since_.find(it->first);
    const bool overdue = since != dirty_since_.end() && now - since->second > debounce_max;
    due.push_back({overdue, distinct_vehicles_locked(it->first), it->first, std::move(f)});
    ++it;
  }
  std::stable_sort(due.begin(), due.end(), [](const Due& a, const Due& b) {
    return a.overdue != b.overdue ? a.overdue : a.vehicles > b.vehicles;
  });
  for (auto& d : due) {
    if (d.footprint.conflicts(ahead)) {
      add(d.footprint);
      continue;
    }
    dirty_.erase(d.section_id);
    dirty_since_.erase(d.section_id);
    in_flight_.emplace(d.section_id, std::move(d.footprint));
    return Request{d.section_id, std::nullopt};
  }
  return std::nullopt;
}

void SolverCore::solve_loop() {
  std::unique_lock lk(mu_);
  while (true) {
    if (stop_) return;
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
    auto next_due = Clock::time_point::max();
    const std::size_t dirty_before = dirty_.size();
    std::optional<Request> job = pick_locked(Clock::now(), next_due);
    if (!job) {
      if (dirty_.size() != dirty_before) cv_.notify_all();  // sections set aside (waiting): maybe idle now
      // Woken by a new pass, request, finished solve or the ingest going quiet.
      if (next_due == Clock::time_point::max()) cv_.wait(lk);
      else cv_.wait_until(lk, next_due);
      continue;
    }
    ++solves_busy_;
    stats_.peak_solves_in_flight = std::max(stats_.peak_solves_in_flight, in_flight_.size());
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
    in_flight_.erase(job->section_id);
    if (--solves_busy_ == 0) stats_.heap_between_solves_bytes = heap_in_use_bytes();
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
  double load_s = 0;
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
    const auto t0 = Clock::now();
    segs = state_.load_segments(req.section_id, ids);
    load_s = seconds_since(t0);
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
    check_wheelbases(*section, book, segs);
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
    stats_.load_seconds_total += load_s;
    if (result.status == SectionStatus::fast_path) {
      ++stats_.fast_path_solves;
      stats_.fast_path_seconds_total += result.solve_seconds;
    }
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
    return chunks_.empty() && !ingest_busy_ && matching_.empty() && !matching_busy_ && solves_busy_ == 0 &&
           requests_.empty() && dirty_.empty();
  });
}

SolverStats SolverCore::stats() const {
  std::lock_guard lk(mu_);
  SolverStats s = stats_;
  s.queued_bytes = queued_bytes_;
  s.queue_length = chunks_.size() + matching_.size() + dirty_.size() + requests_.size() + (ingest_busy_ ? 1 : 0) +
                   (matching_busy_ ? 1 : 0) + solves_busy_;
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
          {"storage_errors", d(storage_errors)},         {"segments_in_window", d(segments_in_window)},
          {"heap_between_solves_mib", d(heap_between_solves_bytes) / (1 << 20)},
          // timings (solver_core.h)
          {"convert_seconds_total", convert_seconds_total}, {"match_seconds_total", match_seconds_total},
          {"encode_seconds_total", encode_seconds_total},   {"commit_seconds_total", commit_seconds_total},
          {"commits", d(commits)},                          {"load_seconds_total", load_seconds_total},
          {"fast_path_solves", d(fast_path_solves)},        {"fast_path_seconds_total", fast_path_seconds_total},
          {"wheelbase_corrections", d(wheelbase_corrections)}};
}

}  // namespace roadfleet::services
