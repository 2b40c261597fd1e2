#include "roadfleet/store/profile_store.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <limits>
#include <cstring>
#include <functional>
#include <mutex>
#include <tuple>

#include "roadfleet/sqlite/migrations.h"
#include "roadfleet/sqlite/statement.h"
#include "roadfleet/sqlite/transaction.h"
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

using sqlite::Statement;

// *_blob columns: IEEE-754 doubles, little-endian, 8 bytes per value (never NULL).
void bind_doubles(Statement& st, int i, const std::vector<double>& v) {
  st.bind_blob(i, v.data(), v.size() * sizeof(double));
}

std::vector<double> read_doubles(const Statement& q, int c, const std::string& where) {
  const std::string_view bytes = q.blob_view(c);
  if (bytes.size() % sizeof(double) != 0)
    throw StoreError(where + ": corrupt blob column " + std::to_string(c) + " (" + std::to_string(bytes.size()) +
                     " bytes, not a multiple of 8)");
  std::vector<double> out(bytes.size() / sizeof(double));
  if (!bytes.empty()) std::memcpy(out.data(), bytes.data(), bytes.size());
  return out;
}

constexpr std::string_view kSectionColumns =
    "r.section_id, r.revision, r.road_id, r.direction, r.start_m, r.end_m, r.spacing_m, r.elevations_blob, "
    "r.pass_spread_blob, r.pass_spread_rms_m, r.iri_m_per_km, r.iso8608_class, r.n_vehicles, r.n_passes, "
    "r.vehicle_ids_list, r.updated_unix_ns, s.min_lat_deg, s.min_lon_deg, s.max_lat_deg, s.max_lon_deg, "
    "r.iri_low_m_per_km, r.iri_high_m_per_km, r.flags_list";

SectionProfileRecord read_section(const Statement& q, const std::string& where) {
  SectionProfileRecord r;
  r.section_id = q.text(0);
  r.revision = static_cast<std::uint32_t>(q.int64(1));
  r.road_id = q.text(2);
  r.direction = q.text(3);
  r.start_m = q.real(4);
  r.end_m = q.real(5);
  r.spacing_m = q.real(6);
  r.elevations_m = read_doubles(q, 7, where);
  r.pass_spread_m = read_doubles(q, 8, where);
  r.pass_spread_rms_m = q.real(9);
  r.iri_m_per_km = q.real(10);
  r.iso8608_class = q.text(11);
  r.n_vehicles = static_cast<std::uint32_t>(q.int64(12));
  r.n_passes = static_cast<std::uint32_t>(q.int64(13));
  r.vehicle_ids = split_list(q.text(14));
  r.updated_unix_ns = q.int64(15);
  if (!q.is_null(16) && !q.is_null(17) && !q.is_null(18) && !q.is_null(19))
    r.bbox = LatLonBox{q.real(16), q.real(17), q.real(18), q.real(19)};
  // NULL (stored before schema 3, or NaN bound): unknown.
  r.iri_low_m_per_km = q.is_null(20) ? std::numeric_limits<double>::quiet_NaN() : q.real(20);
  r.iri_high_m_per_km = q.is_null(21) ? std::numeric_limits<double>::quiet_NaN() : q.real(21);
  r.flags = split_list(q.text(22));
  return r;
}

constexpr std::string_view kCalibrationColumns =
    "c.vehicle_id, c.revision, c.model, c.parameter_names_list, c.parameters_blob, c.n_sections, c.objective, "
    "c.updated_unix_ns";

VehicleCalibrationRecord read_calibration(const Statement& q, const std::string& where) {
  VehicleCalibrationRecord r;
  r.vehicle_id = q.text(0);
  r.revision = static_cast<std::uint32_t>(q.int64(1));
  r.model = q.text(2);
  r.parameter_names = split_list(q.text(3));
  r.parameters = read_doubles(q, 4, where);
  r.n_sections = static_cast<std::uint32_t>(q.int64(5));
  r.objective = q.real(6);
  r.updated_unix_ns = q.int64(7);
  return r;
}

sqlite::OpenOptions open_options(const StoreOptions& o) {
  sqlite::OpenOptions so;
  so.kind = "roadfleet profile store";
  so.read_only = o.read_only;
  so.busy_timeout_ms = o.busy_timeout_ms;
  so.foreign_keys = true;
  so.check_integrity = o.check_integrity;
  return so;
}

}  // namespace

bool SectionProfileRecord::operator==(const SectionProfileRecord& o) const {
  const auto same = [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); };
  return section_id == o.section_id && road_id == o.road_id && direction == o.direction && start_m == o.start_m &&
         end_m == o.end_m && spacing_m == o.spacing_m && elevations_m == o.elevations_m &&
         pass_spread_m == o.pass_spread_m && pass_spread_rms_m == o.pass_spread_rms_m &&
         iri_m_per_km == o.iri_m_per_km && same(iri_low_m_per_km, o.iri_low_m_per_km) &&
         same(iri_high_m_per_km, o.iri_high_m_per_km) && flags == o.flags && iso8608_class == o.iso8608_class &&
         n_vehicles == o.n_vehicles && n_passes == o.n_passes && vehicle_ids == o.vehicle_ids &&
         revision == o.revision && updated_unix_ns == o.updated_unix_ns && bbox == o.bbox;
}

struct ProfileStore::Impl {
  Impl(const std::filesystem::path& file, const StoreOptions& options)
      : path(file), where(file.string()), db(file, open_options(options)) {}

  std::filesystem::path path;
  std::string where;  // path as text, prefix of every error
  sqlite::Database db;
  mutable std::mutex mutex;

  std::vector<SectionProfileRecord> query_sections(std::string_view where_clause,
                                                   const std::function<void(Statement&)>& bind) {
    std::string sql = "SELECT ";
    sql += kSectionColumns;
    sql += " FROM sections s JOIN section_revisions r ON r.section_id = s.section_id AND r.revision = "
           "s.latest_revision ";
    sql += where_clause;
    // Sorted here, not by ORDER BY: SQLite's sorter would copy every row with its blobs.
    Statement q(db, sql);
    if (bind) bind(q);
    std::vector<SectionProfileRecord> out;
    while (q.step()) out.push_back(read_section(q, where));
    std::sort(out.begin(), out.end(), [](const SectionProfileRecord& a, const SectionProfileRecord& b) {
      return std::tie(a.road_id, a.direction, a.start_m, a.section_id) <
             std::tie(b.road_id, b.direction, b.start_m, b.section_id);
    });
    return out;
  }
};

ProfileStore::ProfileStore(const std::filesystem::path& file, const StoreOptions& options)
    : impl_(std::make_unique<Impl>(file, options)) {
  auto& im = *impl_;
  // WAL + NORMAL (libs/sqlite): a commit is durable against a process crash; only a power
  // loss can lose the last commits before a checkpoint (the solver republishes them anyway).
  if (options.read_only) {
    sqlite::require_latest(im.db, schema_migrations());
    return;
  }
  // Migrations: each in its own transaction together with its user_version bump.
  sqlite::migrate(im.db, schema_migrations(), options.migrate_to_version);
  // Integrity of the stored latest-state pointers (cheap; catches hand-edited files).
  Statement fk(im.db, "PRAGMA foreign_key_check");
  if (fk.step()) throw StoreError(im.where + ": foreign key violation in table '" + fk.text(0) + "'");
}

ProfileStore::~ProfileStore() = default;
ProfileStore::ProfileStore(ProfileStore&&) noexcept = default;
ProfileStore& ProfileStore::operator=(ProfileStore&&) noexcept = default;

int ProfileStore::latest_schema_version() { return sqlite::latest_version(schema_migrations()); }

int ProfileStore::schema_version() const {
  std::lock_guard lock(impl_->mutex);
  return sqlite::user_version(impl_->db);
}

const std::filesystem::path& ProfileStore::path() const { return impl_->path; }

bool ProfileStore::put_section(const SectionProfileRecord& r) {
  if (r.section_id.empty()) throw std::invalid_argument("put_section: empty section_id");
  auto& im = *impl_;
  std::lock_guard lock(im.mutex);
  sqlite::Transaction tx(im.db);
  {
    Statement cur(im.db, "SELECT latest_revision FROM sections WHERE section_id = ?1");
    cur.bind(1, r.section_id);
    if (cur.step() && static_cast<std::int64_t>(r.revision) <= cur.int64(0)) return false;
  }
  Statement ins(im.db,
                "INSERT INTO section_revisions (section_id, revision, road_id, direction, start_m, end_m, spacing_m, "
                "elevations_blob, pass_spread_blob, pass_spread_rms_m, iri_m_per_km, iso8608_class, n_vehicles, "
                "n_passes, vehicle_ids_list, updated_unix_ns, stored_unix_ns, iri_low_m_per_km, iri_high_m_per_km, "
                "flags_list) "
                "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20)");
  ins.bind(1, r.section_id)
      .bind(2, static_cast<std::int64_t>(r.revision))
      .bind(3, r.road_id)
      .bind(4, r.direction)
      .bind(5, r.start_m)
      .bind(6, r.end_m)
      .bind(7, r.spacing_m)
      .bind(10, r.pass_spread_rms_m)
      .bind(11, r.iri_m_per_km)
      .bind(12, r.iso8608_class)
      .bind(13, static_cast<std::int64_t>(r.n_vehicles))
      .bind(14, static_cast<std::int64_t>(r.n_passes))
      .bind(15, join_list(r.vehicle_ids))
      .bind(16, r.updated_unix_ns)
      .bind(17, unix_now_ns())
      .bind(20, join_list(r.flags));
  // An unknown interval is stored as NULL.
  if (std::isfinite(r.iri_low_m_per_km)) ins.bind(18, r.iri_low_m_per_km);
  if (std::isfinite(r.iri_high_m_per_km)) ins.bind(19, r.iri_high_m_per_km);
  bind_doubles(ins, 8, r.elevations_m);
  bind_doubles(ins, 9, r.pass_spread_m);
  ins.run();
  Statement up(im.db,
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
  tx.commit();
  return true;
}

bool ProfileStore::set_section_bbox(std::string_view section_id, const LatLonBox& b) {
  auto& im = *impl_;
  std::lock_guard lock(im.mutex);
  Statement up(im.db,
               "UPDATE sections SET min_lat_deg = ?2, min_lon_deg = ?3, max_lat_deg = ?4, max_lon_deg = ?5 "
               "WHERE section_id = ?1");
  up.bind(1, section_id).bind(2, b.min_lat_deg).bind(3, b.min_lon_deg).bind(4, b.max_lat_deg).bind(5, b.max_lon_deg);
  up.run();
  return im.db.changes() > 0;
}

bool ProfileStore::put_calibration(const VehicleCalibrationRecord& r) {
  if (r.vehicle_id.empty()) throw std::invalid_argument("put_calibration: empty vehicle_id");
  auto& im = *impl_;
  std::lock_guard lock(im.mutex);
  sqlite::Transaction tx(im.db);
  {
    Statement cur(im.db, "SELECT latest_revision FROM vehicles WHERE vehicle_id = ?1");
    cur.bind(1, r.vehicle_id);
    if (cur.step() && static_cast<std::int64_t>(r.revision) <= cur.int64(0)) return false;
  }
  Statement ins(im.db,
                "INSERT INTO calibration_revisions (vehicle_id, revision, model, parameter_names_list, "
                "parameters_blob, n_sections, objective, updated_unix_ns, stored_unix_ns) "
                "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)");
  ins.bind(1, r.vehicle_id)
      .bind(2, static_cast<std::int64_t>(r.revision))
      .bind(3, r.model)
      .bind(4, join_list(r.parameter_names))
      .bind(6, static_cast<std::int64_t>(r.n_sections))
      .bind(7, r.objective)
      .bind(8, r.updated_unix_ns)
      .bind(9, unix_now_ns());
  bind_doubles(ins, 5, r.parameters);
  ins.run();
  Statement up(im.db,
               "INSERT INTO vehicles (vehicle_id, latest_revision) VALUES (?1, ?2) "
               "ON CONFLICT (vehicle_id) DO UPDATE SET latest_revision = excluded.latest_revision");
  up.bind(1, r.vehicle_id).bind(2, static_cast<std::int64_t>(r.revision));
  up.run();
  tx.commit();
  return true;
}

std::optional<std::uint32_t> ProfileStore::section_revision(std::string_view section_id) const {
  auto& im = *impl_;
  std::lock_guard lock(im.mutex);
  Statement q(im.db, "SELECT latest_revision FROM sections WHERE section_id = ?1");
  q.bind(1, section_id);
  if (!q.step()) return std::nullopt;
  return static_cast<std::uint32_t>(q.int64(0));
}

std::optional<SectionProfileRecord> ProfileStore::section(std::string_view section_id) const {
  std::lock_guard lock(impl_->mutex);
  auto v = impl_->query_sections("WHERE s.section_id = ?1", [&](Statement& q) { q.bind(1, section_id); });
  if (v.empty()) return std::nullopt;
  return std::move(v.front());
}

std::vector<SectionProfileRecord> ProfileStore::sections() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->query_sections("", {});
}

std::vector<SectionProfileRecord> ProfileStore::sections_by_road(std::string_view road_id) const {
  std::lock_guard lock(impl_->mutex);
  return impl_->query_sections("WHERE s.road_id = ?1", [&](Statement& q) { q.bind(1, road_id); });
}

std::vector<SectionProfileRecord> ProfileStore::sections_in_bbox(const LatLonBox& b) const {
  std::lock_guard lock(impl_->mutex);
  return impl_->query_sections(
      "WHERE s.min_lat_deg <= ?3 AND s.max_lat_deg >= ?1 AND s.min_lon_deg <= ?4 AND s.max_lon_deg >= ?2",
      [&](Statement& q) { q.bind(1, b.min_lat_deg).bind(2, b.min_lon_deg).bind(3, b.max_lat_deg).bind(4, b.max_lon_deg); });
}

std::vector<SectionProfileRecord> ProfileStore::sections_iri_above(double iri_m_per_km) const {
  std::lock_guard lock(impl_->mutex);
  return impl_->query_sections("WHERE s.iri_m_per_km > ?1", [&](Statement& q) { q.bind(1, iri_m_per_km); });
}

std::vector<SectionProfileRecord> ProfileStore::history(std::string_view section_id) const {
  auto& im = *impl_;
  std::lock_guard lock(im.mutex);
  std::string sql = "SELECT ";
  sql += kSectionColumns;
  sql += " FROM section_revisions r LEFT JOIN sections s ON s.section_id = r.section_id "
         "WHERE r.section_id = ?1 ORDER BY r.revision";
  Statement q(im.db, sql);
  q.bind(1, section_id);
  std::vector<SectionProfileRecord> out;
  while (q.step()) out.push_back(read_section(q, im.where));
  return out;
}

std::optional<VehicleCalibrationRecord> ProfileStore::calibration(std::string_view vehicle_id) const {
  auto& im = *impl_;
  std::lock_guard lock(im.mutex);
  std::string sql = "SELECT ";
  sql += kCalibrationColumns;
  sql += " FROM vehicles v JOIN calibration_revisions c ON c.vehicle_id = v.vehicle_id AND c.revision = "
         "v.latest_revision WHERE v.vehicle_id = ?1";
  Statement q(im.db, sql);
  q.bind(1, vehicle_id);
  if (!q.step()) return std::nullopt;
  return read_calibration(q, im.where);
}

std::vector<VehicleCalibrationRecord> ProfileStore::calibrations() const {
  auto& im = *impl_;
  std::lock_guard lock(im.mutex);
  std::string sql = "SELECT ";
  sql += kCalibrationColumns;
  sql += " FROM vehicles v JOIN calibration_revisions c ON c.vehicle_id = v.vehicle_id AND c.revision = "
         "v.latest_revision ORDER BY v.vehicle_id";
  Statement q(im.db, sql);
  std::vector<VehicleCalibrationRecord> out;
  while (q.step()) out.push_back(read_calibration(q, im.where));
  return out;
}

std::vector<VehicleCalibrationRecord> ProfileStore::calibration_history(std::string_view vehicle_id) const {
  auto& im = *impl_;
  std::lock_guard lock(im.mutex);
  std::string sql = "SELECT ";
  sql += kCalibrationColumns;
  sql += " FROM calibration_revisions c WHERE c.vehicle_id = ?1 ORDER BY c.revision";
  Statement q(im.db, sql);
  q.bind(1, vehicle_id);
  std::vector<VehicleCalibrationRecord> out;
  while (q.step()) out.push_back(read_calibration(q, im.where));
  return out;
}

StoreCounts ProfileStore::counts() const {
  auto& im = *impl_;
  std::lock_guard lock(im.mutex);
  Statement q(im.db,
              "SELECT (SELECT count(*) FROM sections), (SELECT count(*) FROM section_revisions), "
              "(SELECT count(*) FROM vehicles), (SELECT count(*) FROM calibration_revisions)");
  StoreCounts c;
  if (q.step()) {
    c.sections = static_cast<std::size_t>(q.int64(0));
    c.section_revisions = static_cast<std::size_t>(q.int64(1));
    c.vehicles = static_cast<std::size_t>(q.int64(2));
    c.calibration_revisions = static_cast<std::size_t>(q.int64(3));
  }
  return c;
}

}  // namespace roadfleet
