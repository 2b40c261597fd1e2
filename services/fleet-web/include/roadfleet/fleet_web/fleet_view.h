#pragma once
// What fleet-web knows of the fleet: the latest revision of every section profile and
// vehicle calibration it received (fleet/section_profiles, fleet/vehicle_calibrations;
// transient-local, so a late-joining fleet-web gets the stored state at once), the
// revisions of each section it saw while running (its own history, used when the
// profile store does not answer a history query), and the last fleet/health of every
// service. No DDS calls here: main wires the subscribers to put().
//
// Thread safety: every member may be called from any thread (one mutex); readers get
// copies. version() grows by one with every accepted section or calibration,
// health_version() with every health sample, so pages poll them to know when to fetch again.
#include <cstdint>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "roadfleet.h"
#include "roadfleet/geo/road_network.h"
#include "roadfleet/store/profile_store.h"

namespace roadfleet::fleet_web {

/// One revision of a section as the IRI history shows it (no profile samples).
struct SectionRevision {
  std::uint32_t revision = 0;
  std::int64_t updated_unix_ns = 0;
  double iri_m_per_km = 0.0;
  /// The IRI's 90 % interval; NaN: not carried by this revision.
  double iri_low_m_per_km = std::numeric_limits<double>::quiet_NaN();
  double iri_high_m_per_km = std::numeric_limits<double>::quiet_NaN();
  double pass_spread_rms_m = 0.0;
  std::string iso8608_class;
  std::uint32_t n_vehicles = 0;
  std::uint32_t n_passes = 0;
};
SectionRevision revision_of(const SectionProfileRecord& record);

/// The last fleet/health sample of one service, and when fleet-web received it.
struct ServiceHealth {
  std::string service_id, service_kind, state;
  std::vector<std::pair<std::string, double>> counters;
  std::int64_t unix_ns = 0;           ///< the service's own time stamp
  std::int64_t received_unix_ns = 0;  ///< fleet-web's clock when it arrived
  std::uint32_t pid = 0;
};

struct FleetViewCounters {
  std::uint64_t profiles_received = 0, profiles_rejected = 0, profiles_stale = 0;
  std::uint64_t calibrations_received = 0, calibrations_rejected = 0, calibrations_stale = 0;
  std::uint64_t health_received = 0;
};

class FleetView {
 public:
  /// `network`: the road network the sections are drawn on (nullopt: no map geometry).
  explicit FleetView(std::optional<RoadNetwork> network = std::nullopt);

  /// Stores the sample if valid (services::validate) and newer than the one held (an
  /// older or equal revision is counted stale and ignored). Returns the rejection reason
  /// (naming the field), empty when accepted or stale.
  std::string put(const fleet::SectionProfile& sample);
  std::string put(const fleet::VehicleCalibration& sample);
  /// Keeps the latest health per service_id (by the service's time stamp).
  void put(const fleet::Health& sample, std::int64_t received_unix_ns);

  std::uint64_t version() const;
  std::uint64_t health_version() const;
  FleetViewCounters counters() const;
  const std::optional<RoadNetwork>& network() const { return network_; }

  /// Latest revision of every section, by section id.
  std::vector<SectionProfileRecord> sections() const;
  std::optional<SectionProfileRecord> section(const std::string& section_id) const;
  /// The revisions of a section received while running, oldest first (empty if unknown).
  std::vector<SectionRevision> revisions_seen(const std::string& section_id) const;
  /// Latest calibration of every vehicle, by vehicle id.
  std::vector<VehicleCalibrationRecord> vehicles() const;
  /// Last health of every service, by service id.
  std::vector<ServiceHealth> services() const;

 private:
  std::optional<RoadNetwork> network_;
  mutable std::mutex mu_;
  std::uint64_t version_ = 0, health_version_ = 0;
  FleetViewCounters counters_;
  std::map<std::string, SectionProfileRecord> sections_;
  std::map<std::string, std::vector<SectionRevision>> revisions_;
  std::map<std::string, VehicleCalibrationRecord> vehicles_;
  std::map<std::string, ServiceHealth> services_;
};

}  // namespace roadfleet::fleet_web
