#include "roadfleet/store/profile_store.h"

#include <sqlite3.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <bit>
#include <tuple>
#include <cstring>
#include <functional>
#include <mutex>

#include "roadfleet/store/schema.h"
#include "roadfleet/store/unix_time.h"

namespace roadfleet {
namespace {

static_assert(std::endian::native == std::endian::little, "blob encoding assumes a little-endian host");

std::string join_list(const std::vector<std::string>& v) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) out += '\n';
    out += v[i];
  }
  return out;
}

std::vector<std::string> split_list(std::string_view s) {
  std::vector<std::string> out;
  if (s.empty()) return out;
  std::size_t pos = 0;
  while (true) {
    const auto nl = s.find('\n', pos);
    out.emplace_back(s.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos));
    if (nl == std::string_view::npos) break;
    pos = nl + 1;
  }
  return out;
}

// RAII prepared statement bound to one connection; errors name the store file.
class Stmt {
 public:
  Stmt(sqlite3* db, const std::string& where, std::string_view sql) : db_(db), where_(where) {
    if (sqlite3_prepare_v2(db, sql.data(), static_cast<int>(sql.size()), &st_, nullptr) != SQLITE_OK)
      fail("prepare");
  }
  ~Stmt() { sqlite3_finalize(st_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  Stmt& bind(int i, std::string_view s) {
    check(sqlite3_bind_text(st_, i, s.data(), static_cast<int>(s.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Stmt& bind(int i, double v) {
    check(sqlite3_bind_double(st_, i, v));
    return *this;
  }
  Stmt& bind(int i, std::int64_t v) {
    check(sqlite3_bind_int64(st_, i, v));
    return *this;
  }
  Stmt& bind(int i, const std::vector<double>& v) {
    // Zero-length blobs must still be non-NULL (columns are NOT NULL).
    static const char kEmpty = 0;
    const void* p = v.empty() ? static_cast<const void*>(&kEmpty) : static_cast<const void*>(v.data());
    check(sqlite3_bind_blob(st_, i, p, static_cast<int>(v.size() * sizeof(double)), SQLITE_TRANSIENT));
    return *this;
  }
  Stmt& bind_null(int i) {
    check(sqlite3_bind_null(st_, i));
    return *this;
  }
  /// true: a row is available; false: done.
  bool step() {
    const int rc = sqlite3_step(st_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail("step");
  }
  void run() {
    while (step()) {
    }
  }

  bool is_null(int c) const { return sqlite3_column_type(st_, c) == SQLITE_NULL; }
  double real(int c) const { return sqlite3_column_double(st_, c); }
  std::int64_t integer(int c) const { return sqlite3_column_int64(st_, c); }
  std::string text(int c) const {
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(st_, c));
    return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(st_, c))) : std::string();
  }
  std::vector<double> doubles(int c) const {
    const void* p = sqlite3_column_blob(st_, c);
    const auto n = static_cast<std::size_t>(sqlite3_column_bytes(st_, c));
    if (n % sizeof(double) != 0)
      throw StoreError(where_ + ": corrupt blob column " + std::to_string(c) + " (" + std::to_string(n) +
                       " bytes, not a multiple of 8)");
    std::vector<double> out(n / sizeof(double));
    if (n) std::memcpy(out.data(), p, n);
    return out;
  }

 private:
  void check(int rc) {
    if (rc != SQLITE_OK) fail("bind");
  }
  [[noreturn]] void fail(const char* what) {
    throw StoreError(where_ + ": SQLite " + what + " failed: " + sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  const std::string& where_;
  sqlite3_stmt* st_ = nullptr;
};

constexpr std::string_view kSectionColumns =
    "r.section_id, r.revision, r.road_id, r.direction, r.start_m, r.end_m, r.spacing_m, r.elevations_blob, "
    "r.band_spread_blob, r.band_uncertainty_m, r.iri_m_per_km, r.iso8608_class, r.n_vehicles, r.n_passes, "
    "r.vehicle_ids_list, r.updated_unix_ns, s.min_lat_deg, s.min_lon_deg, s.max_lat_deg, s.max_lon_deg";

SectionProfileRecord read_section(const Stmt& q) {
  SectionProfileRecord r;
  r.section_id = q.text(0);
  r.revision = static_cast<std::uint32_t>(q.integer(1));
  r.road_id = q.text(2);
  r.direction = q.text(3);
  r.start_m = q.real(4);
  r.end_m = q.real(5);
  r.spacing_m = q.real(6);
  r.elevations_m = q.doubles(7);
  r.band_spread_m = q.doubles(8);
  r.band_uncertainty_m = q.real(9);
  r.iri_m_per_km = q.real(10);
  r.iso8608_class = q.text(11);
  r.n_vehicles = static_cast<std::uint32_t>(q.integer(12));
  r.n_passes = static_cast<std::uint32_t>(q.integer(13));
  r.vehicle_ids = split_list(q.text(14));
  r.updated_unix_ns = q.integer(15);
  if (!q.is_null(16) && !q.is_null(17) && !q.is_null(18) && !q.is_null(19))
    r.bbox = LatLonBox{q.real(16), q.real(17), q.real(18), q.real(19)};
  return r;
}

constexpr std::string_view kCalibrationColumns =
    "c.vehicle_id, c.revision, c.model, c.parameter_names_list, c.parameters_blob, c.n_sections, c.objective, "
    "c.updated_unix_ns";

VehicleCalibrationRecord read_calibration(const Stmt& q) {
  VehicleCalibrationRecord r;
  r.vehicle_id = q.text(0);
  r.revision = static_cast<std::uint32_t>(q.integer(1));
  r.model = q.text(2);
  r.parameter_names = split_list(q.text(3));
  r.parameters = q.doubles(4);
  r.n_sections = static_cast<std::uint32_t>(q.integer(5));
  r.objective = q.real(6);
  r.updated_unix_ns = q.integer(7);
  return r;
}

}  // namespace

struct ProfileStore::Impl {
  std::filesystem::path path;
  std::string where;  // path as text, prefix of every error
  sqlite3* db = nullptr;
  mutable std::mutex mutex;

  ~Impl() {
    if (db) sqlite3_close_v2(db);
  }

  void exec(std::string_view sql, const char* what) {
    char* err = nullptr;
    const std::string s(sql);
    if (sqlite3_exec(db, s.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      std::string msg = err ? err : sqlite3_errmsg(db);
      sqlite3_free(err);
      throw StoreError(where + ": " + what + ": " + msg);
    }
  }

  int user_version() {
    Stmt q(db, where, "PRAGMA user_version");
    return q.step() ? static_cast<int>(q.integer(0)) : 0;
  }

  // Runs f inside BEGIN IMMEDIATE ... COMMIT (rolled back if f throws).
  template <class F>
  auto transaction(F&& f) {
    exec("BEGIN IMMEDIATE", "begin transaction");
    try {
      auto result = f();
      exec("COMMIT", "commit");
      return result;
    } catch (...) {
      sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  }

  std::vector<SectionProfileRecord> query_sections(std::string_view where_clause,
                                                   const std::function<void(Stmt&)>& bind) const {
    std::string sql = "SELECT ";
    sql += kSectionColumns;
    sql += " FROM sections s JOIN section_revisions r ON r.section_id = s.section_id AND r.revision = "
           "s.latest_revision ";
    sql += where_clause;
    // Sorted here, not by ORDER BY: SQLite's sorter would copy every row with its blobs.
    Stmt q(db, where, sql);
    if (bind) bind(q);
    std::vector<SectionProfileRecord> out;
    while (q.step()) out.push_back(read_section(q));
    std::sort(out.begin(), out.end(), [](const SectionProfileRecord& a, const SectionProfileRecord& b) {
      return std::tie(a.road_id, a.direction, a.start_m, a.section_id) <
             std::tie(b.road_id, b.direction, b.start_m, b.section_id);
    });
    return out;
  }
};

ProfileStore::ProfileStore(const std::filesystem::path& file, const StoreOptions& options)
    : impl_(std::make_unique<Impl>()) {
  auto& im = *impl_;
  im.path = file;
  im.where = file.string();
  const int flags = options.read_only ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  if (sqlite3_open_v2(im.where.c_str(), &im.db, flags | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
    const std::string msg = im.db ? sqlite3_errmsg(im.db) : "out of memory";
    throw StoreError(im.where + ": cannot open profile store: " + msg);
  }
  sqlite3_extended_result_codes(im.db, 1);
  sqlite3_busy_timeout(im.db, options.busy_timeout_ms);

  // The first statement reading the header detects files that are not databases.
  int version = 0;
  try {
    version = im.user_version();
  } catch (const StoreError&) {
    throw StoreError(im.where + ": not a roadfleet profile store (SQLite: " + sqlite3_errmsg(im.db) + ")");
  }
  const int latest = latest_schema_version();
  if (version > latest)
    throw StoreError(im.where + ": schema version " + std::to_string(version) +
                     " is newer than this program knows (" + std::to_string(latest) +
                     "); use a newer roadfleet build");
  if (!options.read_only) {
    Stmt wal(im.db, im.where, "PRAGMA journal_mode=WAL");
    if (wal.step() && wal.text(0) != "wal")
      spdlog::warn("{}: journal mode is '{}', not WAL", im.where, wal.text(0));
  }
  im.exec("PRAGMA foreign_keys=ON", "enable foreign keys");
  // WAL + NORMAL: a commit is durable against a process crash; only a power loss can lose
  // the last commits before a checkpoint (the solver republishes them anyway).
  if (!options.read_only) im.exec("PRAGMA synchronous=NORMAL", "set synchronous");
  if (options.read_only) {
    if (version != latest)
      throw StoreError(im.where + ": schema version " + std::to_string(version) + " needs migrating to " +
                       std::to_string(latest) + "; open it read-write once");
    return;
  }

  // Migrations: each in its own transaction together with its user_version bump.
  const int target = options.migrate_to_version > 0 ? std::min(options.migrate_to_version, latest) : latest;
  for (const auto& m : schema_migrations()) {
    if (m.version <= version || m.version > target) continue;
    im.transaction([&] {
      im.exec(m.sql, ("migration " + std::string(m.file)).c_str());
      im.exec("PRAGMA user_version=" + std::to_string(m.version), "set user_version");
      return 0;
    });
    spdlog::debug("{}: applied schema migration {}", im.where, m.file);
    version = m.version;
  }
  // Integrity of the stored latest-state pointers (cheap; catches hand-edited files).
  Stmt fk(im.db, im.where, "PRAGMA foreign_key_check");
  if (fk.step()) throw StoreError(im.where + ": foreign key violation in table '" + fk.text(0) + "'");
}

ProfileStore::~ProfileStore() = default;
ProfileStore::ProfileStore(ProfileStore&&) noexcept = default;
ProfileStore& ProfileStore::operator=(ProfileStore&&) noexcept = default;

int ProfileStore::latest_schema_version() { return static_cast<int>(schema_migrations().size()); }

int ProfileStore::schema_version() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->user_version();
}

const std::filesystem::path& ProfileStore::path() const { return impl_->path; }

bool ProfileStore::put_section(const SectionProfileRecord& r) {
  if (r.section_id.empty()) throw std::invalid_argument("put_section: empty section_id");
  auto& im = *impl_;
  std::lock_guard lock(im.mutex);
  return im.transaction([&] {
    {
      Stmt cur(im.db, im.where, "SELECT latest_revision FROM sections WHERE section_id = ?1");
      cur.bind(1, r.section_id);
      if (cur.step() && static_cast<std::int64_t>(r.revision) <= cur.integer(0)) return false;
    }
    Stmt ins(im.db, im.where,
             "INSERT INTO section_revisions (section_id, revision, road_id, direction, start_m, end_m, spacing_m, "
             "elevations_blob, band_spread_blob, band_uncertainty_m, iri_m_per_km, iso8608_class, n_vehicles, "
             "n_passes, vehicle_ids_list, updated_unix_ns, stored_unix_ns) "
             "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17)");
    ins.bind(1, r.section_id)
        .bind(2, static_cast<std::int64_t>(r.revision))
        .bind(3, r.road_id)
        .bind(4, r.direction)
        .bind(5, r.start_m)
        .bind(6, r.end_m)
        .bind(7, r.spacing_m)
        .bind(8, r.elevations_m)
        .bind(9, r.band_spread_m)
        .bind(10, r.band_uncertainty_m)
        .bind(11, r.iri_m_per_km)
        .bind(12, r.iso8608_class)
        .bind(13, static_cast<std::int64_t>(r.n_vehicles))
        .bind(14, static_cast<std::int64_t>(r.n_passes))
        .bind(15, join_list(r.vehicle_ids))
        .bind(16, r.updated_unix_ns)
        .bind(17, unix_now_ns());
    ins.run();
    Stmt up(im.db, im.where,
            "INSERT INTO sections (section_id, latest_revision, road_id, iri_m_per_km, min_lat_deg, min_lon_deg, "
            "max_lat_deg, max_lon_deg) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8) "
            "ON CONFLICT (section_id) DO UPDATE SET latest_revision = excluded.latest_revision, "
            "road_id = excluded.road_id, iri_m_per_km = excluded.iri_m_per_km, "
            "min_lat_deg = coalesce(excluded.min_lat_deg, min_lat_deg), "
            "min_lon_deg = coalesce(excluded.min_lon_deg, min_lon_deg), "
            "max_lat_deg = coalesce(excluded.max_lat_deg, max_lat_deg), "
            "max_lon_deg = coalesce(excluded.max_lon_deg, max_lon_deg)");
    up.bind(1, r.section_id)
        .bind(2, static_cast<std::int64_t>(r.revision))
        .bind(3, r.road_id)
        .bind(4, r.iri_m_per_km);
    if (r.bbox) {
      up.bind(5, r.bbox->min_lat_deg).bind(6, r.bbox->min_lon_deg).bind(7, r.bbox->max_lat_deg).bind(8, r.bbox->max_lon_deg);
    } else {
      up.bind_null(5).bind_null(6).bind_null(7).bind_null(8);
    }
    up.run();
    return true;
  });
}

bool ProfileStore::set_section_bbox(std::string_view section_id, const LatLonBox& b) {
  auto& im = *impl_;
  std::lock_guard lock(im.mutex);
  Stmt up(im.db, im.where,
          "UPDATE sections SET min_lat_deg = ?2, min_lon_deg = ?3, max_lat_deg = ?4, max_lon_deg = ?5 "
          "WHERE section_id = ?1");
  up.bind(1, section_id).bind(2, b.min_lat_deg).bind(3, b.min_lon_deg).bind(4, b.max_lat_deg).bind(5, b.max_lon_deg);
  up.run();
  return sqlite3_changes(im.db) > 0;
}

bool ProfileStore::put_calibration(const VehicleCalibrationRecord& r) {
  if (r.vehicle_id.empty()) throw std::invalid_argument("put_calibration: empty vehicle_id");
  auto& im = *impl_;
  std::lock_guard lock(im.mutex);
  return im.transaction([&] {
    {
      Stmt cur(im.db, im.where, "SELECT latest_revision FROM vehicles WHERE vehicle_id = ?1");
      cur.bind(1, r.vehicle_id);
      if (cur.step() && static_cast<std::int64_t>(r.revision) <= cur.integer(0)) return false;
    }
    Stmt ins(im.db, im.where,
             "INSERT INTO calibration_revisions (vehicle_id, revision, model, parameter_names_list, "
             "parameters_blob, n_sections, objective, updated_unix_ns, stored_unix_ns) "
             "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)");
    ins.bind(1, r.vehicle_id)
        .bind(2, static_cast<std::int64_t>(r.revision))
        .bind(3, r.model)
        .bind(4, join_list(r.parameter_names))
        .bind(5, r.parameters)
        .bind(6, static_cast<std::int64_t>(r.n_sections))
        .bind(7, r.objective)
        .bind(8, r.updated_unix_ns)
        .bind(9, unix_now_ns());
    ins.run();
    Stmt up(im.db, im.where,
            "INSERT INTO vehicles (vehicle_id, latest_revision) VALUES (?1, ?2) "
            "ON CONFLICT (vehicle_id) DO UPDATE SET latest_revision = excluded.latest_revision");
    up.bind(1, r.vehicle_id).bind(2, static_cast<std::int64_t>(r.revision));
    up.run();
    return true;
  });
}

std::optional<std::uint32_t> ProfileStore::section_revision(std::string_view section_id) const {
  auto& im = *impl_;
  std::lock_guard lock(im.mutex);
  Stmt q(im.db, im.where, "SELECT latest_revision FROM sections WHERE section_id = ?1");
  q.bind(1, section_id);
  if (!q.step()) return std::nullopt;
  return static_cast<std::uint32_t>(q.integer(0));
}

std::optional<SectionProfileRecord> ProfileStore::section(std::string_view section_id) const {
  std::lock_guard lock(impl_->mutex);
  auto v = impl_->query_sections("WHERE s.section_id = ?1", [&](Stmt& q) { q.bind(1, section_id); });
  if (v.empty()) return std::nullopt;
  return std::move(v.front());
}

std::vector<SectionProfileRecord> ProfileStore::sections() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->query_sections("", {});
}

std::vector<SectionProfileRecord> ProfileStore::sections_by_road(std::string_view road_id) const {
  std::lock_guard lock(impl_->mutex);
  return impl_->query_sections("WHERE s.road_id = ?1", [&](Stmt& q) { q.bind(1, road_id); });
}

std::vector<SectionProfileRecord> ProfileStore::sections_in_bbox(const LatLonBox& b) const {
  std::lock_guard lock(impl_->mutex);
  return impl_->query_sections(
      "WHERE s.min_lat_deg <= ?3 AND s.max_lat_deg >= ?1 AND s.min_lon_deg <= ?4 AND s.max_lon_deg >= ?2",
      [&](Stmt& q) { q.bind(1, b.min_lat_deg).bind(2, b.min_lon_deg).bind(3, b.max_lat_deg).bind(4, b.max_lon_deg); });
}

std::vector<SectionProfileRecord> ProfileStore::sections_iri_above(double iri_m_per_km) const {
  std::lock_guard lock(impl_->mutex);
  return impl_->query_sections("WHERE s.iri_m_per_km > ?1", [&](Stmt& q) { q.bind(1, iri_m_per_km); });
}

std::vector<SectionProfileRecord> ProfileStore::history(std::string_view section_id) const {
  auto& im = *impl_;
  std::lock_guard lock(im.mutex);
  std::string sql = "SELECT ";
  sql += kSectionColumns;
  sql += " FROM section_revisions r LEFT JOIN sections s ON s.section_id = r.section_id "
         "WHERE r.section_id = ?1 ORDER BY r.revision";
  Stmt q(im.db, im.where, sql);
  q.bind(1, section_id);
  std::vector<SectionProfileRecord> out;
  while (q.step()) out.push_back(read_section(q));
  return out;
}

std::optional<VehicleCalibrationRecord> ProfileStore::calibration(std::string_view vehicle_id) const {
  auto& im = *impl_;
  std::lock_guard lock(im.mutex);
  std::string sql = "SELECT ";
  sql += kCalibrationColumns;
  sql += " FROM vehicles v JOIN calibration_revisions c ON c.vehicle_id = v.vehicle_id AND c.revision = "
         "v.latest_revision WHERE v.vehicle_id = ?1";
  Stmt q(im.db, im.where, sql);
  q.bind(1, vehicle_id);
  if (!q.step()) return std::nullopt;
  return read_calibration(q);
}

std::vector<VehicleCalibrationRecord> ProfileStore::calibrations() const {
  auto& im = *impl_;
  std::lock_guard lock(im.mutex);
  std::string sql = "SELECT ";
  sql += kCalibrationColumns;
  sql += " FROM vehicles v JOIN calibration_revisions c ON c.vehicle_id = v.vehicle_id AND c.revision = "
         "v.latest_revision ORDER BY v.vehicle_id";
  Stmt q(im.db, im.where, sql);
  std::vector<VehicleCalibrationRecord> out;
  while (q.step()) out.push_back(read_calibration(q));
  return out;
}

std::vector<VehicleCalibrationRecord> ProfileStore::calibration_history(std::string_view vehicle_id) const {
  auto& im = *impl_;
  std::lock_guard lock(im.mutex);
  std::string sql = "SELECT ";
  sql += kCalibrationColumns;
  sql += " FROM calibration_revisions c WHERE c.vehicle_id = ?1 ORDER BY c.revision";
  Stmt q(im.db, im.where, sql);
  q.bind(1, vehicle_id);
  std::vector<VehicleCalibrationRecord> out;
  while (q.step()) out.push_back(read_calibration(q));
  return out;
}

StoreCounts ProfileStore::counts() const {
  auto& im = *impl_;
  std::lock_guard lock(im.mutex);
  Stmt q(im.db, im.where,
         "SELECT (SELECT count(*) FROM sections), (SELECT count(*) FROM section_revisions), "
         "(SELECT count(*) FROM vehicles), (SELECT count(*) FROM calibration_revisions)");
  StoreCounts c;
  if (q.step()) {
    c.sections = static_cast<std::size_t>(q.integer(0));
    c.section_revisions = static_cast<std::size_t>(q.integer(1));
    c.vehicles = static_cast<std::size_t>(q.integer(2));
    c.calibration_revisions = static_cast<std::size_t>(q.integer(3));
  }
  return c;
}

}  // namespace roadfleet
