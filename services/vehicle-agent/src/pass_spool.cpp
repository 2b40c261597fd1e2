#include "roadfleet/vehicle_agent/pass_spool.h"

#include <algorithm>
#include <sstream>

#include <spdlog/spdlog.h>

#include "roadfleet/passfile/pass_csv.h"
#include "roadfleet/scenario/scenario.h"
#include "roadfleet/services/pass_convert.h"
#include "roadfleet/sqlite/statement.h"

namespace roadfleet::services {

namespace {
sqlite::OpenOptions spool_options() {
  sqlite::OpenOptions o;
  o.kind = "vehicle-agent spool";
  o.create_parent_directories = true;
  o.check_integrity = true;  // a damaged spool fails at start, naming the file
  return o;
}
}  // namespace

PassSpool::PassSpool(const std::filesystem::path& file) : db_(file, spool_options()) {
  sqlite::migrate(db_, spool_migrations());
}

bool PassSpool::add(const Pass& pass) { return add(pass, 0) == AddResult::added; }

PassSpool::AddResult PassSpool::add(const Pass& pass, std::uint64_t max_pending_bytes) {
  std::ostringstream os;
  write_pass_csv(os, pass);
  std::lock_guard lk(mu_);
  if (max_pending_bytes > 0) {
    sqlite::Statement known(db_, "SELECT 1 FROM spool WHERE pass_id=?");
    known.bind(1, dds_pass_id(pass));
    if (known.step()) return AddResult::known;
    sqlite::Statement q(db_, "SELECT count(*), coalesce(sum(length(csv)), 0) FROM spool WHERE state='pending'");
    q.step();
    const auto n = q.int64(0);
    const auto bytes = static_cast<std::uint64_t>(q.int64(1));
    if (n > 0 && bytes + os.str().size() > max_pending_bytes) return AddResult::full;
  }
  sqlite::Statement st(db_,
                       "INSERT OR IGNORE INTO spool(pass_id, vehicle_id, state, added_unix_ns, csv) "
                       "VALUES(?,?,'pending',?,?)");
  st.bind(1, dds_pass_id(pass)).bind(2, pass.vehicle_id).bind(3, unix_now_ns()).bind_blob(4, os.str()).run();
  return db_.changes() > 0 ? AddResult::added : AddResult::known;
}

bool PassSpool::acknowledge(const std::string& pass_id, bool accepted, const std::string& reason) {
  std::lock_guard lk(mu_);
  sqlite::Statement st(db_,
                       "UPDATE spool SET state=?, reason=?, acked_unix_ns=?, csv=NULL WHERE pass_id=? AND "
                       "state='pending'");
  st.bind(1, accepted ? "accepted" : "rejected").bind(2, reason).bind(3, unix_now_ns()).bind(4, pass_id).run();
  return db_.changes() > 0;
}

bool PassSpool::contains(const std::string& pass_id) const {
  std::lock_guard lk(mu_);
  sqlite::Statement st(db_, "SELECT 1 FROM spool WHERE pass_id=?");
  st.bind(1, pass_id);
  return st.step();
}

std::vector<std::string> PassSpool::pending() const {
  std::lock_guard lk(mu_);
  sqlite::Statement st(db_, "SELECT pass_id FROM spool WHERE state='pending' ORDER BY added_unix_ns, pass_id");
  std::vector<std::string> out;
  while (st.step()) out.push_back(st.text(0));
  return out;
}

std::optional<Pass> PassSpool::load(const std::string& pass_id) const {
  std::string csv;
  {
    std::lock_guard lk(mu_);
    sqlite::Statement st(db_, "SELECT csv FROM spool WHERE pass_id=? AND state='pending'");
    st.bind(1, pass_id);
    if (!st.step()) return std::nullopt;
    csv = st.blob(0);
  }
  std::istringstream in(csv);
  return parse_pass_csv(in, "spool:" + pass_id);
}

PassSpool::Counts PassSpool::counts() const {
  std::lock_guard lk(mu_);
  sqlite::Statement st(db_, "SELECT state, count(*), coalesce(sum(length(csv)), 0) FROM spool GROUP BY state");
  Counts c;
  while (st.step()) {
    const auto s = st.text(0);
    const auto n = static_cast<std::size_t>(st.int64(1));
    if (s == "pending") c.pending = n, c.pending_bytes = static_cast<std::uint64_t>(st.int64(2));
    else if (s == "accepted") c.accepted = n;
    else if (s == "rejected") c.rejected = n;
  }
  return c;
}

std::vector<Pass> load_source_passes(const std::string& source, const std::string& vehicle_id,
                                     const std::filesystem::path& scenario_yaml) {
  std::vector<Pass> all;
  if (source == "simulate") {
    if (scenario_yaml.empty()) throw std::runtime_error("source 'simulate' needs a scenario YAML");
    Scenario sc = simulate_scenario(load_scenario_config(scenario_yaml));
    all = std::move(sc.passes);
  } else if (std::filesystem::is_directory(source)) {
    std::vector<PassFileError> errors;
    all = read_pass_directory(source, &errors);
    for (const auto& e : errors) spdlog::warn("source: {} skipped: {}", e.file.string(), e.message);
  } else {
    all.push_back(read_pass_csv(source));
  }
  if (vehicle_id.empty()) return all;
  std::vector<Pass> mine;
  for (auto& p : all)
    if (p.vehicle_id == vehicle_id) mine.push_back(std::move(p));
  if (mine.empty()) spdlog::warn("source '{}' has no pass of vehicle {} (only the spool is sent)", source, vehicle_id);
  return mine;
}

}  // namespace roadfleet::services
