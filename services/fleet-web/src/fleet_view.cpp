#include "roadfleet/fleet_web/fleet_view.h"

#include <algorithm>

#include "roadfleet/services/store_records.h"

namespace roadfleet::fleet_web {

SectionRevision revision_of(const SectionProfileRecord& r) {
  return {r.revision,          r.updated_unix_ns, r.iri_m_per_km, r.iri_low_m_per_km, r.iri_high_m_per_km,
          r.pass_spread_rms_m, r.iso8608_class,   r.n_vehicles,   r.n_passes};
}

FleetView::FleetView(std::optional<RoadNetwork> network) : network_(std::move(network)) {}

std::string FleetView::put(const fleet::SectionProfile& sample) {
  std::string why = services::validate(sample);
  std::lock_guard lk(mu_);
  if (!why.empty()) {
    ++counters_.profiles_rejected;
    return why;
  }
  ++counters_.profiles_received;
  auto it = sections_.find(sample.section_id());
  if (it != sections_.end() && sample.revision() <= it->second.revision) {
    ++counters_.profiles_stale;
    return {};
  }
  SectionProfileRecord r = services::to_record(sample);
  auto& seen = revisions_[r.section_id];
  seen.push_back(revision_of(r));
  sections_[r.section_id] = std::move(r);
  ++version_;
  return {};
}

std::string FleetView::put(const fleet::VehicleCalibration& sample) {
  std::string why = services::validate(sample);
  std::lock_guard lk(mu_);
  if (!why.empty()) {
    ++counters_.calibrations_rejected;
    return why;
  }
  ++counters_.calibrations_received;
  auto it = vehicles_.find(sample.vehicle_id());
  if (it != vehicles_.end() && sample.revision() <= it->second.revision) {
    ++counters_.calibrations_stale;
    return {};
  }
  vehicles_[sample.vehicle_id()] = services::to_record(sample);
  ++version_;
  return {};
}

void FleetView::put(const fleet::Health& h, std::int64_t received_unix_ns) {
  if (h.service_id().empty()) return;
  ServiceHealth s{h.service_id(), h.service_kind(), h.state(), {}, h.unix_ns(), received_unix_ns, h.pid()};
  for (const auto& c : h.counters()) s.counters.emplace_back(c.name(), c.value());
  std::lock_guard lk(mu_);
  ++counters_.health_received;
  auto it = services_.find(s.service_id);
  if (it != services_.end() && h.unix_ns() < it->second.unix_ns) return;  // reordered: keep the newer
  services_[s.service_id] = std::move(s);
  ++health_version_;
}

std::uint64_t FleetView::version() const {
  std::lock_guard lk(mu_);
  return version_;
}

std::uint64_t FleetView::health_version() const {
  std::lock_guard lk(mu_);
  return health_version_;
}

FleetViewCounters FleetView::counters() const {
  std::lock_guard lk(mu_);
  return counters_;
}

std::vector<SectionProfileRecord> FleetView::sections() const {
  std::lock_guard lk(mu_);
  std::vector<SectionProfileRecord> v;
  v.reserve(sections_.size());
  for (const auto& [id, r] : sections_) v.push_back(r);
  return v;
}

std::optional<SectionProfileRecord> FleetView::section(const std::string& section_id) const {
  std::lock_guard lk(mu_);
  auto it = sections_.find(section_id);
  if (it == sections_.end()) return std::nullopt;
  return it->second;
}

std::vector<SectionRevision> FleetView::revisions_seen(const std::string& section_id) const {
  std::lock_guard lk(mu_);
  auto it = revisions_.find(section_id);
  return it == revisions_.end() ? std::vector<SectionRevision>{} : it->second;
}

std::vector<VehicleCalibrationRecord> FleetView::vehicles() const {
  std::lock_guard lk(mu_);
  std::vector<VehicleCalibrationRecord> v;
  for (const auto& [id, r] : vehicles_) v.push_back(r);
  return v;
}

std::vector<ServiceHealth> FleetView::services() const {
  std::lock_guard lk(mu_);
  std::vector<ServiceHealth> v;
  for (const auto& [id, s] : services_) v.push_back(s);
  return v;
}

}  // namespace roadfleet::fleet_web
