#include "roadfleet/fleet_solver/solver_core.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include <spdlog/spdlog.h>

#include "roadfleet/passfile/pass_csv.h"
#include "roadfleet/pipeline/known_vehicles.h"
#include "roadfleet/services/section_result_convert.h"

namespace roadfleet::services {
namespace {
using Clock = std::chrono::steady_clock;

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT);
CREATE TABLE IF NOT EXISTS passes(
  pass_id TEXT PRIMARY KEY, vehicle_id TEXT NOT NULL, model TEXT NOT NULL, accepted INTEGER NOT NULL,
  reason TEXT NOT NULL DEFAULT '', received_unix_ns INTEGER NOT NULL, csv BLOB);
CREATE TABLE IF NOT EXISTS pass_sections(
  pass_id TEXT NOT NULL, section_id TEXT NOT NULL, PRIMARY KEY(pass_id, section_id));
CREATE TABLE IF NOT EXISTS sections(
  section_id TEXT PRIMARY KEY, revision INTEGER NOT NULL DEFAULT 0, dirty INTEGER NOT NULL DEFAULT 0,
  status TEXT NOT NULL DEFAULT '', iri_m_per_km REAL, n_passes INTEGER NOT NULL DEFAULT 0,
  n_vehicles INTEGER NOT NULL DEFAULT 0, updated_unix_ns INTEGER NOT NULL DEFAULT 0);
CREATE TABLE IF NOT EXISTS calibrations(
  vehicle_id TEXT PRIMARY KEY, model TEXT NOT NULL, parameters TEXT NOT NULL, n_sections INTEGER NOT NULL,
  objective REAL, revision INTEGER NOT NULL, updated_unix_ns INTEGER NOT NULL);
INSERT OR IGNORE INTO meta(key, value) VALUES('schema_version', '1');
)sql";

std::string join_doubles(const std::vector<double>& v) {
  std::string s;
  char buf[40];
  for (double x : v) {
    std::snprintf(buf, sizeof buf, "%.17g ", x);
    s += buf;
  }
  return s;
}
std::vector<double> split_doubles(const std::string& s) {
  std::istringstream is(s);
  std::vector<double> v;
  double x;
  while (is >> x) v.push_back(x);
  return v;
}
}  // namespace

SolverCore::SolverCore(RoadNetwork network, PipelineConfig config, std::vector<Vehicle> known_vehicles,
                       SolverSettings settings, SolverOutputs outputs)
    : net_(std::move(network)),
      projector_(net_),
      config_(std::move(config)),
      settings_(std::move(settings)),
      out_(std::move(outputs)),
      db_(settings_.state_db),
      book_(make_calibration_book(config_)) {
  settings_.limits.min_fixes = std::max(settings_.limits.min_fixes, config_.map_matching.min_fixes);
  db_.exec(kSchema);
  add_known_vehicles(known_vehicles, book_, config_);  // calibrations and wheelbases, as fleetctl solve
  for (const Vehicle& v : known_vehicles) models_[v.vehicle_id] = v.model();
  restore();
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
  std::size_t n_pass = 0, n_rej = 0;
  {
    sql::Statement st(db_.handle(), "SELECT pass_id, vehicle_id, model, accepted, reason, csv FROM passes");
    while (st.step()) {
      const std::string id = st.text(0);
      if (st.int64(3) == 0) {
        verdicts_[id] = false;
        reasons_[id] = st.text(4);
        ++n_rej;
        continue;
      }
      try {
        std::istringstream in(st.blob(5));
        const Pass pass = parse_pass_csv(in, "state:" + id);
        auto segs = segment_pass(projector_, pass, config_);
        for (auto& s : segs) {
          s.pass_id = id;
          segments_[s.section_id].push_back(std::move(s));
        }
        models_[pass.vehicle_id] = pass.model;
        verdicts_[id] = true;
        ++n_pass;
      } catch (const std::exception& e) {
        spdlog::error("state: stored pass {} cannot be restored: {}", id, e.what());
      }
    }
  }
  {
    sql::Statement st(db_.handle(), "SELECT section_id, revision, dirty FROM sections");
    while (st.step()) {
      revisions_[st.text(0)] = static_cast<std::uint32_t>(st.int64(1));
      if (st.int64(2) != 0) dirty_[st.text(0)] = Clock::now();
    }
  }
  {
    sql::Statement st(db_.handle(),
                      "SELECT vehicle_id, model, parameters, n_sections, objective, revision FROM calibrations");
    while (st.step()) {
      if (const auto* k = book_.find(st.text(0)); k && k->known) continue;
      fleet::VehicleCalibration v;
      v.vehicle_id(st.text(0));
      v.model(st.text(1));
      const auto model = parse_vehicle_model(st.text(1));
      if (model) v.parameter_names(parameter_names(*model));
      v.parameters(split_doubles(st.text(2)));
      v.n_sections(static_cast<std::uint32_t>(st.int64(3)));
      v.objective(st.real(4));
      try {
        book_.set(from_dds(v));
        calibration_revisions_[v.vehicle_id()] = static_cast<std::uint32_t>(st.int64(5));
        if (model) models_[v.vehicle_id()] = *model;
      } catch (const std::exception& e) {
        spdlog::error("state: calibration of {} cannot be restored: {}", v.vehicle_id(), e.what());
      }
    }
  }
  stats_.stored_passes = n_pass;
  stats_.sections_with_data = segments_.size();
  if (n_pass || n_rej)
    spdlog::info("state {}: restored {} accepted and {} rejected passes, {} sections ({} dirty), {} calibrations",
                 settings_.state_db.string(), n_pass, n_rej, segments_.size(), dirty_.size(), book_.size());
}

void SolverCore::on_chunk(const fleet::Pass& chunk) {
  {
    std::lock_guard lk(mu_);
    chunks_.push_back(chunk);
    ++stats_.chunks_received;
  }
  cv_.notify_all();
}

void SolverCore::reply_error(const fleet::Query& q, int status, const std::string& error) {
  fleet::QueryReply r;
  r.correlation_id(q.correlation_id());
  r.client_id(q.client_id());
  r.status(status);
  r.error(error);
  if (out_.reply) out_.reply(r);
}

void SolverCore::on_query(const fleet::Query& q) {
  if (q.kind() != "resolve") return;  // other kinds are the profile store's
  std::string section_id;
  for (const auto& a : q.arguments())
    if (a.name() == "section_id") section_id = a.value();
  if (section_id.empty()) return reply_error(q, 1, "resolve: argument section_id missing");
  if (!net_.find_section(section_id)) return reply_error(q, 2, "resolve: unknown section " + section_id);
  {
    std::lock_guard lk(mu_);
    requests_.push_back({section_id, q});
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
  if (out_.ack) out_.ack(a);
}

void SolverCore::ingest_loop() {
  std::unique_lock lk(mu_);
  while (true) {
    cv_.wait_for(lk, std::chrono::seconds(5), [this] { return stop_ || !chunks_.empty(); });
    if (stop_) return;
    for (const auto& id : reassembler_.expire(Clock::now(), settings_.chunk_timeout))
      spdlog::warn("pass {}: incomplete after {} s, dropped (the agent resends it)", id,
                   settings_.chunk_timeout.count());
    if (chunks_.empty()) continue;
    fleet::Pass chunk = std::move(chunks_.front());
    chunks_.pop_front();
    ingest_busy_ = true;
    lk.unlock();
    try {
      handle_chunk(chunk);
    } catch (const std::exception& e) {  // never crash on input
      spdlog::error("pass {}: {}", chunk.pass_id(), e.what());
      ack(chunk.pass_id(), chunk.vehicle_id(), false, std::string("internal error: ") + e.what());
    }
    lk.lock();
    stats_.partial_passes = reassembler_.pending();
    ingest_busy_ = false;
    cv_.notify_all();
  }
}

void SolverCore::handle_chunk(const fleet::Pass& chunk) {
  const std::string& id = chunk.pass_id();
  {
    std::lock_guard lk(mu_);
    if (auto it = verdicts_.find(id); it != verdicts_.end()) {
      ++stats_.passes_duplicate;
      const bool accepted = it->second;
      const std::string reason = accepted ? "" : reasons_[id];
      if (chunk.chunk_index() + 1 == chunk.chunk_count() || chunk.chunk_count() <= 1)
        ack(id, chunk.vehicle_id(), accepted, reason);
      return;
    }
  }
  std::optional<PassReassembler::Complete> done;
  std::string reason;
  try {
    done = reassembler_.add(chunk);
  } catch (const PassConvertError& e) {
    reason = std::string("chunk: ") + e.what();
  }
  if (!done && reason.empty()) return;  // waiting for more chunks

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
  // Persist first, ack after commit: an acked pass survives a crash.
  {
    std::lock_guard dl(db_mu_);
    sql::Transaction tx(db_);
    std::string csv;
    if (accepted) {
      std::ostringstream os;
      write_pass_csv(os, pass);
      csv = os.str();
    }
    sql::Statement ins(db_.handle(),
                       "INSERT OR REPLACE INTO passes(pass_id, vehicle_id, model, accepted, reason, received_unix_ns, "
                       "csv) VALUES(?,?,?,?,?,?,?)");
    ins.bind(1, id).bind(2, chunk.vehicle_id()).bind(3, chunk.model()).bind(4, accepted ? 1 : 0).bind(5, reason);
    ins.bind(6, unix_now_ns());
    if (accepted) ins.bind_blob(7, csv);
    else ins.bind_null(7);
    ins.run();
    for (const auto& s : segs) {
      sql::Statement ps(db_.handle(), "INSERT OR IGNORE INTO pass_sections(pass_id, section_id) VALUES(?,?)");
      ps.bind(1, id).bind(2, s.section_id).run();
      sql::Statement ss(db_.handle(),
                        "INSERT INTO sections(section_id, dirty) VALUES(?,1) "
                        "ON CONFLICT(section_id) DO UPDATE SET dirty=1");
      ss.bind(1, s.section_id).run();
    }
    tx.commit();
  }
  {
    std::lock_guard lk(mu_);
    ++stats_.passes_received;
    verdicts_[id] = accepted;
    if (accepted) {
      ++stats_.passes_accepted;
      ++stats_.stored_passes;
      models_[pass.vehicle_id] = pass.model;
      for (auto& s : segs) {
        s.pass_id = id;
        const std::string sid = s.section_id;
        segments_[sid].push_back(std::move(s));
        dirty_[sid] = Clock::now();
        waiting_.erase(sid);
      }
      stats_.sections_with_data = segments_.size();
    } else {
      ++stats_.passes_rejected;
      reasons_[id] = reason;
    }
  }
  cv_.notify_all();
  if (accepted)
    spdlog::info("pass {} accepted ({} samples, {} sections)", id, pass.size(), segs.size());
  else
    spdlog::warn("pass {} rejected: {}", id, reason);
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
  if (distinct_vehicles_locked(section_id) >= config_.min_distinct_vehicles) return true;
  if (!config_.fast_path) return false;
  std::lock_guard bl(book_mu_);
  for (const auto& s : it->second)
    if (!book_.is_calibrated(s.vehicle_id)) return false;
  return true;
}

void SolverCore::solve_loop() {
  std::unique_lock lk(mu_);
  const auto debounce = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(settings_.debounce_s));
  while (true) {
    if (stop_) return;
    std::optional<Request> job;
    if (!requests_.empty()) {
      job = std::move(requests_.front());
      requests_.pop_front();
    } else {
      const auto now = Clock::now();
      auto next_due = Clock::time_point::max();
      std::string best;
      std::size_t best_n = 0;
      for (auto it = dirty_.begin(); it != dirty_.end();) {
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
    } catch (const std::exception& e) {
      spdlog::error("section {}: solve failed: {}", job->section_id, e.what());
      if (job->query) reply_error(*job->query, 3, e.what());
    }
    lk.lock();
    solve_busy_ = false;
    cv_.notify_all();
  }
}

void SolverCore::solve_one(const Request& req) {
  const auto section = net_.find_section(req.section_id);
  if (!section) {
    if (req.query) reply_error(*req.query, 2, "unknown section " + req.section_id);
    return;
  }
  std::vector<PassSegment> segs;
  {
    std::lock_guard lk(mu_);
    if (auto it = segments_.find(req.section_id); it != segments_.end()) segs = it->second;
  }
  if (segs.empty()) {
    if (req.query) reply_error(*req.query, 2, "section " + req.section_id + ": no passes");
    return;
  }
  SectionResult result;
  std::vector<VehicleCalibration> updated;
  {
    std::lock_guard bl(book_mu_);
    result = solve_section(*section, segs, book_, config_);
    for (const auto& c : result.calibrations)
      if (const auto* merged = book_.find(c.vehicle_id)) updated.push_back(*merged);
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
      ++stats_.sections_solved;
    }
    for (const auto& c : updated) cal_out.push_back(to_dds(c, ++calibration_revisions_[c.vehicle_id], now_ns));
  }
  {
    std::lock_guard dl(db_mu_);
    sql::Transaction tx(db_);
    bool still_dirty = false;
    {
      std::lock_guard lk(mu_);
      still_dirty = dirty_.count(req.section_id) > 0;
    }
    sql::Statement st(db_.handle(),
                      "INSERT INTO sections(section_id, revision, dirty, status, iri_m_per_km, n_passes, n_vehicles, "
                      "updated_unix_ns) VALUES(?1,?2,?3,?4,?5,?6,?7,?8) ON CONFLICT(section_id) DO UPDATE SET "
                      "revision=max(revision, ?2), dirty=?3, status=?4, iri_m_per_km=?5, n_passes=?6, n_vehicles=?7, "
                      "updated_unix_ns=?8");
    st.bind(1, req.section_id).bind(2, static_cast<std::int64_t>(revision)).bind(3, still_dirty ? 1 : 0);
    st.bind(4, result.status).bind(5, result.iri_m_per_km).bind(6, static_cast<std::int64_t>(result.n_passes));
    st.bind(7, static_cast<std::int64_t>(result.n_vehicles)).bind(8, now_ns).run();
    for (const auto& c : cal_out) {
      sql::Statement cs(db_.handle(),
                        "INSERT OR REPLACE INTO calibrations(vehicle_id, model, parameters, n_sections, objective, "
                        "revision, updated_unix_ns) VALUES(?,?,?,?,?,?,?)");
      cs.bind(1, c.vehicle_id()).bind(2, c.model()).bind(3, join_doubles(c.parameters()));
      cs.bind(4, static_cast<std::int64_t>(c.n_sections())).bind(5, c.objective());
      cs.bind(6, static_cast<std::int64_t>(c.revision())).bind(7, now_ns).run();
    }
    tx.commit();
  }
  if (result.has_profile()) {
    spdlog::info("section {}: {} ({} passes, {} vehicles), IRI {:.2f} m/km, class {}, revision {}, {:.2f} s",
                 req.section_id, result.status, result.n_passes, result.n_vehicles, result.iri_m_per_km,
                 to_string(result.iso_class), revision, result.solve_seconds);
    const fleet::SectionProfile profile = to_dds(result, revision, now_ns);
    if (out_.profile) out_.profile(profile);
    if (req.query) {
      fleet::QueryReply r;
      r.correlation_id(req.query->correlation_id());
      r.client_id(req.query->client_id());
      r.status(0);
      r.profiles({profile});
      if (out_.reply) out_.reply(r);
    }
  } else {
    spdlog::info("section {}: {} {}", req.section_id, result.status, result.message);
    if (req.query) reply_error(*req.query, 2, result.status + (result.message.empty() ? "" : ": " + result.message));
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

bool SolverCore::wait_idle(std::chrono::milliseconds timeout) {
  std::unique_lock lk(mu_);
  return cv_.wait_for(lk, timeout, [this] {
    return chunks_.empty() && !ingest_busy_ && !solve_busy_ && requests_.empty() && dirty_.empty();
  });
}

SolverStats SolverCore::stats() const {
  std::lock_guard lk(mu_);
  SolverStats s = stats_;
  s.queue_length = chunks_.size() + dirty_.size() + requests_.size() + (ingest_busy_ ? 1 : 0) + (solve_busy_ ? 1 : 0);
  return s;
}

}  // namespace roadfleet::services
