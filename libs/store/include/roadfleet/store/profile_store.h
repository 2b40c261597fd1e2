#pragma once
// The profile store (docs/architecture.md): one SQLite file holding every revision of every
// section profile and vehicle calibration, plus each one's latest revision, for the
// profile-store service and offline tools. No DDS here.
//
// File (libs/sqlite): WAL journal (readers do not block the writer), busy timeout, foreign
// keys on. Schema: libs/store/schema/NNNN_*.sql applied in order as migrations, the
// version kept in PRAGMA user_version. Opening a file whose version is newer than this
// build knows, or a file that is not a SQLite database, throws StoreError naming the file.
//
// Revisions: put_*() stores a record only if its revision is newer (greater) than the
// stored latest one; otherwise it is a no-op returning false, so redelivered DDS samples
// are idempotent. Every stored revision is kept (history()).
//
// Thread safety: all members may be called from several threads (one internal mutex).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "roadfleet/sqlite/database.h"

namespace roadfleet {

/// Store file unusable: cannot open, not a database, newer schema (sqlite::SchemaError),
/// failed statement. what() starts with the file path.
using StoreError = sqlite::Error;

/// WGS84 latitude/longitude box in degrees (min <= max; no antimeridian wrap).
struct LatLonBox {
  double min_lat_deg = 0.0;
  double min_lon_deg = 0.0;
  double max_lat_deg = 0.0;
  double max_lon_deg = 0.0;
  /// Boxes overlap (touching edges count).
  bool intersects(const LatLonBox& o) const {
    return min_lat_deg <= o.max_lat_deg && o.min_lat_deg <= max_lat_deg && min_lon_deg <= o.max_lon_deg &&
           o.min_lon_deg <= max_lon_deg;
  }
  bool operator==(const LatLonBox&) const = default;
};

/// One revision of a section's consensus profile (every field of fleet::SectionProfile).
struct SectionProfileRecord {
  std::string section_id;  ///< `<road_id>/<fwd|rev>/<index>`
  std::string road_id;
  std::string direction;   ///< "fwd" or "rev"
  double start_m = 0.0;    ///< road chainage of the first elevation sample
  double end_m = 0.0;      ///< road chainage of the section end
  double spacing_m = 0.0;  ///< spacing of elevations_m
  std::vector<double> elevations_m;
  std::vector<double> pass_spread_m;  ///< per sample: std of the aligned passes about the consensus (may be empty)
  double pass_spread_rms_m = 0.0;     ///< RMS of pass_spread_m
  /// 90 % interval of iri_m_per_km (NaN: unknown, e.g. revisions stored before schema 3).
  double iri_low_m_per_km = std::numeric_limits<double>::quiet_NaN();
  double iri_high_m_per_km = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::string> flags;     ///< e.g. few_vehicles, wide_interval
  double iri_m_per_km = 0.0;
  std::string iso8608_class;
  std::uint32_t n_vehicles = 0;
  std::uint32_t n_passes = 0;
  std::vector<std::string> vehicle_ids;
  std::uint32_t revision = 0;
  std::int64_t updated_unix_ns = 0;
  /// Section extent. On put: if set, replaces the stored box; if empty, the stored box is
  /// kept. On read: the box currently stored for the section (same for every revision).
  std::optional<LatLonBox> bbox;

  /// Field by field; NaN equals NaN (an unknown interval is the same unknown).
  bool operator==(const SectionProfileRecord&) const;
};

/// One revision of a vehicle's calibrated parameters (every field of fleet::VehicleCalibration).
struct VehicleCalibrationRecord {
  std::string vehicle_id;
  std::string model;  ///< "half_car" or "sprung_mass"
  std::vector<std::string> parameter_names;
  std::vector<double> parameters;  ///< same order as parameter_names
  std::uint32_t n_sections = 0;
  double objective = 0.0;
  std::uint32_t revision = 0;
  std::int64_t updated_unix_ns = 0;

  bool operator==(const VehicleCalibrationRecord&) const = default;
};

struct StoreOptions {
  int busy_timeout_ms = 5000;
  /// Apply migrations only up to this version (0: all). Only to create old-format files
  /// in tests: the store's queries need the latest schema.
  int migrate_to_version = 0;
  /// Open an existing file read-only (no migration; its schema must be the latest).
  bool read_only = false;
  /// PRAGMA quick_check at open (the profile-store service): damaged pages fail at start.
  bool check_integrity = false;
};

struct StoreCounts {
  std::size_t sections = 0;           ///< distinct sections
  std::size_t section_revisions = 0;  ///< stored revisions, all sections
  std::size_t vehicles = 0;
  std::size_t calibration_revisions = 0;
};

class ProfileStore {
 public:
  /// Opens (creating if needed) and migrates the file. Throws StoreError.
  explicit ProfileStore(const std::filesystem::path& file, const StoreOptions& options = {});
  ~ProfileStore();
  ProfileStore(ProfileStore&&) noexcept;
  ProfileStore& operator=(ProfileStore&&) noexcept;
  ProfileStore(const ProfileStore&) = delete;
  ProfileStore& operator=(const ProfileStore&) = delete;

  /// Schema version this build knows (number of migrations).
  static int latest_schema_version();
  /// PRAGMA user_version of the open file.
  int schema_version() const;
  const std::filesystem::path& path() const;

  /// Stores a new revision; false (no-op) if revision <= the stored latest one.
  /// Throws std::invalid_argument for an empty section_id.
  bool put_section(const SectionProfileRecord& record);
  /// Sets the stored bounding box of an already stored section; false if unknown.
  bool set_section_bbox(std::string_view section_id, const LatLonBox& box);
  /// Stores a new calibration revision; false (no-op) if not newer.
  bool put_calibration(const VehicleCalibrationRecord& record);

  /// Latest revision number of a section, nullopt if unknown.
  std::optional<std::uint32_t> section_revision(std::string_view section_id) const;
  /// Latest revision of one section.
  std::optional<SectionProfileRecord> section(std::string_view section_id) const;
  /// Latest revision of every section, ordered by road_id, direction, start_m.
  std::vector<SectionProfileRecord> sections() const;
  std::vector<SectionProfileRecord> sections_by_road(std::string_view road_id) const;
  /// Sections whose stored box intersects `box` (sections without a box are left out).
  std::vector<SectionProfileRecord> sections_in_bbox(const LatLonBox& box) const;
  /// Sections with iri_m_per_km > threshold (strictly).
  std::vector<SectionProfileRecord> sections_iri_above(double iri_m_per_km) const;
  /// Every stored revision of a section, oldest first (empty if unknown).
  std::vector<SectionProfileRecord> history(std::string_view section_id) const;

  std::optional<VehicleCalibrationRecord> calibration(std::string_view vehicle_id) const;
  /// Latest calibration of every vehicle, ordered by vehicle_id.
  std::vector<VehicleCalibrationRecord> calibrations() const;
  /// Every stored calibration revision of a vehicle, oldest first.
  std::vector<VehicleCalibrationRecord> calibration_history(std::string_view vehicle_id) const;

  StoreCounts counts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace roadfleet
