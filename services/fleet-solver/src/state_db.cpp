#include "roadfleet/fleet_solver/state_db.h"

#include <cstdio>
#include <sstream>

#include "roadfleet/sqlite/statement.h"
#include "roadfleet/sqlite/transaction.h"

namespace roadfleet::services {
namespace {

sqlite::OpenOptions state_options() {
  sqlite::OpenOptions o;
  o.kind = "fleet-solver state file";
  o.create_parent_directories = true;
  o.check_integrity = true;  // a damaged state file fails at start, naming the file
  return o;
}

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

SolverStateDb::SolverStateDb(const std::filesystem::path& file) : db_(file, state_options()) {
  sqlite::migrate(db_, solver_state_migrations());
}

void SolverStateDb::for_each_pass(const std::function<void(const StoredPass&)>& visit) {
  sqlite::Statement st(db_, "SELECT pass_id, vehicle_id, model, accepted, reason, csv FROM passes");
  while (st.step()) {
    StoredPass p;
    p.pass_id = st.text(0);
    p.vehicle_id = st.text(1);
    p.model = st.text(2);
    p.accepted = st.int64(3) != 0;
    p.reason = st.text(4);
    if (p.accepted) p.csv = st.blob(5);
    visit(p);
  }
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

void SolverStateDb::record_pass(const StoredPass& pass, std::int64_t received_unix_ns,
                                const std::vector<std::string>& section_ids) {
  sqlite::Transaction tx(db_);
  sqlite::Statement ins(db_,
                        "INSERT OR REPLACE INTO passes(pass_id, vehicle_id, model, accepted, reason, received_unix_ns, "
                        "csv) VALUES(?,?,?,?,?,?,?)");
  ins.bind(1, pass.pass_id).bind(2, pass.vehicle_id).bind(3, pass.model).bind(4, pass.accepted ? 1 : 0);
  ins.bind(5, pass.reason).bind(6, received_unix_ns);
  if (pass.accepted) ins.bind_blob(7, pass.csv);
  else ins.bind_null(7);
  ins.run();
  sqlite::Statement link(db_, "INSERT OR IGNORE INTO pass_sections(pass_id, section_id) VALUES(?,?)");
  sqlite::Statement dirty(db_,
                          "INSERT INTO sections(section_id, dirty) VALUES(?,1) "
                          "ON CONFLICT(section_id) DO UPDATE SET dirty=1");
  for (const auto& section_id : section_ids) {
    link.reset();
    link.bind(1, pass.pass_id).bind(2, section_id).run();
    dirty.reset();
    dirty.bind(1, section_id).run();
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
