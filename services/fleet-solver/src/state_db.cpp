#include "roadfleet/fleet_solver/state_db.h"

#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "roadfleet/sqlite/statement.h"
#include "roadfleet/sqlite/transaction.h"

namespace roadfleet::services {
namespace {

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

std::string_view doubles_blob(const std::vector<double>& v) {
  return {reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double)};
}

std::vector<double> blob_doubles(std::string_view b, std::size_t n, const std::string& what) {
  if (b.size() != n * sizeof(double))
    throw sqlite::Error("fleet-solver state: pass_segments." + what + ": " + std::to_string(b.size()) +
                        " bytes, expected " + std::to_string(n) + " samples x 8");
  std::vector<double> v(n);
  if (n) std::memcpy(v.data(), b.data(), b.size());
  return v;
}

constexpr const char* kSegmentColumns =
    "section_id, pass_id, vehicle_id, model, dt_s, first_sample, forward, wheelbase_m, max_speed_mps, "
    "match_residual_rms_m, n_samples, wheelbase_given";

/// The header columns (kSegmentColumns, 0..11) of the current row.
PassSegment segment_header(const sqlite::Statement& st) {
  PassSegment s;
  s.section_id = st.text(0);
  s.pass_id = st.text(1);
  s.vehicle_id = st.text(2);
  const auto model = parse_vehicle_model(st.text(3));
  if (!model) throw sqlite::Error("fleet-solver state: pass_segments.model: unknown model '" + st.text(3) + "'");
  s.model = *model;
  s.dt_s = st.real(4);
  s.first_sample = static_cast<std::size_t>(st.int64(5));
  s.forward = st.int64(6) != 0;
  s.wheelbase_m = st.real(7);
  s.max_speed_mps = st.real(8);
  s.match_residual_rms_m = st.real(9);
  s.wheelbase_given = st.int64(11) != 0;
  return s;
}

void insert_segments(sqlite::Database& db, const std::vector<PassSegment>& segments) {
  sqlite::Statement ins(db, std::string("INSERT OR REPLACE INTO pass_segments(") + kSegmentColumns +
                                ", accel_mps2, pitch_rate_radps, front_chainage_m) VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  for (const auto& s : segments) {
    if (s.front_chainage_m.size() != s.accel_mps2.size() ||
        (!s.pitch_rate_radps.empty() && s.pitch_rate_radps.size() != s.accel_mps2.size()))
      throw std::invalid_argument("segment " + s.pass_id + " " + s.section_id + ": arrays of different lengths");
    ins.reset();
    ins.bind(1, s.section_id).bind(2, s.pass_id).bind(3, s.vehicle_id).bind(4, std::string(to_string(s.model)));
    ins.bind(5, s.dt_s).bind(6, static_cast<std::int64_t>(s.first_sample)).bind(7, s.forward ? 1 : 0);
    ins.bind(8, s.wheelbase_m).bind(9, s.max_speed_mps).bind(10, s.match_residual_rms_m);
    ins.bind(11, static_cast<std::int64_t>(s.accel_mps2.size())).bind(12, s.wheelbase_given ? 1 : 0);
    ins.bind_blob(13, doubles_blob(s.accel_mps2)).bind_blob(14, doubles_blob(s.pitch_rate_radps));
    ins.bind_blob(15, doubles_blob(s.front_chainage_m)).run();
  }
}

constexpr const char* kPassColumns = "pass_id, vehicle_id, model, accepted, reason, csv, body";

/// The kPassColumns of the current row.
SolverStateDb::StoredPass stored_pass(const sqlite::Statement& st) {
  SolverStateDb::StoredPass p{st.text(0), st.text(1), st.text(2), st.int64(3) != 0, st.text(4), {}, {}};
  if (p.accepted) {
    p.csv = st.blob(5);
    p.body = st.blob(6);
  }
  return p;
}

/// The links, dirty marks and rows of segments of stored passes (inside a transaction).
void insert_pass_segments(sqlite::Database& db, const std::vector<PassSegment>& segments) {
  sqlite::Statement link(db, "INSERT OR IGNORE INTO pass_sections(pass_id, section_id) VALUES(?,?)");
  sqlite::Statement dirty(db,
                          "INSERT INTO sections(section_id, dirty) VALUES(?,1) "
                          "ON CONFLICT(section_id) DO UPDATE SET dirty=1");
  for (const auto& seg : segments) {
    link.reset();
    link.bind(1, seg.pass_id).bind(2, seg.section_id).run();
    dirty.reset();
    dirty.bind(1, seg.section_id).run();
  }
  insert_segments(db, segments);
}

}  // namespace

SolverStateDb::SolverStateDb(const std::filesystem::path& file)
    : db_(file, "fleet-solver state file", solver_state_migrations()) {}

void SolverStateDb::for_each_pass(const std::function<void(const StoredPass&)>& visit) {
  sqlite::Statement st(db_, std::string("SELECT ") + kPassColumns + " FROM passes");
  while (st.step()) visit(stored_pass(st));
}

std::optional<SolverStateDb::StoredPass> SolverStateDb::find_pass(const std::string& pass_id) {
  sqlite::Statement st(db_, std::string("SELECT ") + kPassColumns + " FROM passes WHERE pass_id=?");
  st.bind(1, pass_id);
  if (!st.step()) return std::nullopt;
  return stored_pass(st);
}

std::size_t SolverStateDb::accepted_passes() {
  sqlite::Statement st(db_, "SELECT count(*) FROM passes WHERE accepted=1");
  return st.step() ? static_cast<std::size_t>(st.int64(0)) : 0;
}

std::vector<std::pair<std::string, std::string>> SolverStateDb::vehicle_models() {
  // The model of each vehicle's latest accepted pass (SQLite: the bare column of max()'s row).
  sqlite::Statement st(db_,
                       "SELECT vehicle_id, model, max(received_unix_ns) FROM passes WHERE accepted=1 GROUP BY vehicle_id");
  std::vector<std::pair<std::string, std::string>> out;
  while (st.step()) out.emplace_back(st.text(0), st.text(1));
  return out;
}

namespace {
std::vector<std::string> unsegmented_pass_ids(sqlite::Database& db, const std::string& where) {
  sqlite::Statement st(db, "SELECT pass_id FROM passes p WHERE accepted=1 AND no_sections=0 AND NOT EXISTS "
                           "(SELECT 1 FROM pass_segments s WHERE s.pass_id = p.pass_id)" + where);
  std::vector<std::string> out;
  while (st.step()) out.push_back(st.text(0));
  return out;
}
}  // namespace

std::vector<std::string> SolverStateDb::passes_without_segments() { return unsegmented_pass_ids(db_, ""); }

std::vector<std::string> SolverStateDb::passes_never_matched() {
  return unsegmented_pass_ids(db_, " AND NOT EXISTS (SELECT 1 FROM pass_sections l WHERE l.pass_id = p.pass_id)");
}

void SolverStateDb::for_each_segment_header(const std::function<void(const PassSegment&)>& visit) {
  sqlite::Statement st(db_, std::string("SELECT ") + kSegmentColumns + " FROM pass_segments");
  while (st.step()) visit(segment_header(st));
}

std::vector<PassSegment> SolverStateDb::load_segments(const std::string& section_id,
                                                      const std::vector<std::string>& pass_ids) {
  sqlite::Statement st(db_, std::string("SELECT ") + kSegmentColumns +
                                ", accel_mps2, pitch_rate_radps, front_chainage_m FROM pass_segments "
                                "WHERE section_id=? AND pass_id=?");
  std::vector<PassSegment> out;
  out.reserve(pass_ids.size());
  for (const auto& id : pass_ids) {
    st.reset();
    st.bind(1, section_id).bind(2, id);
    if (!st.step()) continue;
    PassSegment s = segment_header(st);
    const auto n = static_cast<std::size_t>(st.int64(10));
    s.accel_mps2 = blob_doubles(st.blob_view(12), n, "accel_mps2");
    const std::string_view pitch = st.blob_view(13);
    s.pitch_rate_radps = blob_doubles(pitch, pitch.empty() ? 0 : n, "pitch_rate_radps");
    s.front_chainage_m = blob_doubles(st.blob_view(14), n, "front_chainage_m");
    out.push_back(std::move(s));
  }
  return out;
}

void SolverStateDb::add_segments(const std::vector<PassSegment>& segments) {
  sqlite::Transaction tx(db_);
  insert_segments(db_, segments);
  tx.commit();
}

std::vector<SolverStateDb::StoredSection> SolverStateDb::sections() {
  sqlite::Statement st(db_, "SELECT section_id, revision, dirty FROM sections");
  std::vector<StoredSection> out;
  while (st.step()) out.push_back({st.text(0), static_cast<std::uint32_t>(st.int64(1)), st.int64(2) != 0});
  return out;
}

std::vector<SolverStateDb::StoredCalibration> SolverStateDb::calibrations() {
  sqlite::Statement st(db_, "SELECT vehicle_id, model, parameters, n_sections, objective, revision FROM calibrations");
  std::vector<StoredCalibration> out;
  while (st.step())
    out.push_back({st.text(0), st.text(1), split_doubles(st.text(2)), static_cast<std::uint32_t>(st.int64(3)),
                   st.real(4), static_cast<std::uint32_t>(st.int64(5))});
  return out;
}

std::vector<SolverStateDb::StoredWheelbase> SolverStateDb::vehicle_wheelbases() {
  sqlite::Statement st(db_, "SELECT vehicle_id, wheelbase_m, previous_wheelbase_m, state FROM vehicle_wheelbases");
  std::vector<StoredWheelbase> out;
  while (st.step()) out.push_back({st.text(0), st.real(1), st.real(2), static_cast<int>(st.int64(3))});
  return out;
}

void SolverStateDb::record_wheelbase_correction(const StoredWheelbase& w, bool forget_calibration,
                                                const std::vector<std::string>& sections, std::int64_t updated_unix_ns) {
  sqlite::Transaction tx(db_);
  sqlite::Statement st(db_,
                       "INSERT OR REPLACE INTO vehicle_wheelbases(vehicle_id, wheelbase_m, previous_wheelbase_m, state, "
                       "updated_unix_ns) VALUES(?,?,?,?,?)");
  st.bind(1, w.vehicle_id).bind(2, w.wheelbase_m).bind(3, w.previous_m).bind(4, static_cast<std::int64_t>(w.state));
  st.bind(5, updated_unix_ns).run();
  if (forget_calibration) {
    sqlite::Statement forget(db_, "DELETE FROM calibrations WHERE vehicle_id=?");
    forget.bind(1, w.vehicle_id).run();
  }
  sqlite::Statement dirty(db_, "UPDATE sections SET dirty=1 WHERE section_id=?");
  for (const auto& id : sections) {
    dirty.reset();
    dirty.bind(1, id).run();
  }
  tx.commit();
}

void SolverStateDb::record_pass(const StoredPass& pass, std::int64_t received_unix_ns,
                                const std::vector<PassSegment>& segments) {
  record_passes({PassRecord{pass, segments}}, received_unix_ns);
}

void SolverStateDb::record_passes(const std::vector<PassRecord>& passes, std::int64_t received_unix_ns) {
  if (passes.empty()) return;
  sqlite::Transaction tx(db_);
  sqlite::Statement ins(db_,
                        "INSERT OR REPLACE INTO passes(pass_id, vehicle_id, model, accepted, reason, received_unix_ns, "
                        "csv, body) VALUES(?,?,?,?,?,?,?,?)");
  for (const auto& [pass, segments] : passes) {
    ins.reset();
    ins.bind(1, pass.pass_id).bind(2, pass.vehicle_id).bind(3, pass.model).bind(4, pass.accepted ? 1 : 0);
    ins.bind(5, pass.reason).bind(6, received_unix_ns);
    if (pass.accepted && pass.body.empty()) ins.bind_blob(7, pass.csv);
    else ins.bind_null(7);
    if (pass.accepted && !pass.body.empty()) ins.bind_blob(8, pass.body);
    else ins.bind_null(8);
    ins.run();
    insert_pass_segments(db_, segments);
  }
  tx.commit();
}

void SolverStateDb::record_segments(const std::vector<PassSegment>& segments,
                                    const std::vector<std::string>& unmatched_pass_ids) {
  sqlite::Transaction tx(db_);
  insert_pass_segments(db_, segments);
  sqlite::Statement none(db_, "UPDATE passes SET no_sections=1 WHERE pass_id=?");
  for (const auto& id : unmatched_pass_ids) {
    none.reset();
    none.bind(1, id).run();
  }
  tx.commit();
}

void SolverStateDb::record_solve(const SectionSolve& s, const std::vector<StoredCalibration>& calibrations) {
  sqlite::Transaction tx(db_);
  sqlite::Statement st(db_,
                       "INSERT INTO sections(section_id, revision, dirty, status, iri_m_per_km, n_passes, n_vehicles, "
                       "updated_unix_ns) VALUES(?1,?2,?3,?4,?5,?6,?7,?8) ON CONFLICT(section_id) DO UPDATE SET "
                       "revision=max(revision, ?2), dirty=?3, status=?4, iri_m_per_km=?5, n_passes=?6, n_vehicles=?7, "
                       "updated_unix_ns=?8");
  st.bind(1, s.section_id).bind(2, static_cast<std::int64_t>(s.revision)).bind(3, s.still_dirty ? 1 : 0);
  st.bind(4, s.status).bind(5, s.iri_m_per_km).bind(6, static_cast<std::int64_t>(s.n_passes));
  st.bind(7, static_cast<std::int64_t>(s.n_vehicles)).bind(8, s.updated_unix_ns).run();
  sqlite::Statement cs(db_,
                       "INSERT OR REPLACE INTO calibrations(vehicle_id, model, parameters, n_sections, objective, "
                       "revision, updated_unix_ns) VALUES(?,?,?,?,?,?,?)");
  for (const auto& c : calibrations) {
    cs.reset();
    cs.bind(1, c.vehicle_id).bind(2, c.model).bind(3, join_doubles(c.parameters));
    cs.bind(4, static_cast<std::int64_t>(c.n_sections)).bind(5, c.objective);
    cs.bind(6, static_cast<std::int64_t>(c.revision)).bind(7, s.updated_unix_ns).run();
  }
  tx.commit();
}

void SolverStateDb::raise_revision(const std::string& section_id, std::uint32_t revision) {
  sqlite::Statement st(db_,
                       "INSERT INTO sections(section_id, revision) VALUES(?1, ?2) ON CONFLICT(section_id) DO UPDATE "
                       "SET revision=max(revision, ?2)");
  st.bind(1, section_id).bind(2, static_cast<std::int64_t>(revision)).run();
}

}  // namespace roadfleet::services
