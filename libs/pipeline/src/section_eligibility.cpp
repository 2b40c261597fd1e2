#include "roadfleet/pipeline/section_eligibility.h"

#include <algorithm>
#include <set>

namespace roadfleet {

SectionEligibility decide_section_eligibility(std::span<const PassSegment> segments, const CalibrationBook& book,
                                              const PipelineConfig& config) {
  SectionEligibility e;
  if (segments.empty()) {
    e.reason = "no passes";
    return e;
  }
  std::set<std::string> half_cars, sprung;
  for (const auto& s : segments) (s.model == VehicleModel::half_car ? half_cars : sprung).insert(s.vehicle_id);
  e.model = half_cars.size() >= sprung.size() ? VehicleModel::half_car : VehicleModel::sprung_mass;
  e.mixed_models = !half_cars.empty() && !sprung.empty();
  if (e.mixed_models) e.reason = "mixed vehicle models: only " + std::string(to_string(e.model)) + " passes used; ";
  for (const auto& s : segments) {
    if (s.model != e.model) continue;
    ++e.n_passes;
    if (std::find(e.vehicle_ids.begin(), e.vehicle_ids.end(), s.vehicle_id) == e.vehicle_ids.end())
      e.vehicle_ids.push_back(s.vehicle_id);
  }
  for (const auto& id : e.vehicle_ids) {
    const VehicleCalibration* c = book.find(id);
    const bool calibrated = c && book.is_calibrated(id) && c->model == e.model;
    e.calibrated.push_back(calibrated);
    e.n_calibrated += calibrated;
  }
  const std::size_t n_vehicles = e.vehicle_ids.size();
  const bool all_calibrated = config.fast_path && e.n_calibrated == n_vehicles;
  if (all_calibrated) {
    if (e.n_passes >= config.min_fast_path_passes) {
      e.path = SolvePath::fast_path;
      return e;
    }
    e.reason += std::to_string(e.n_passes) + " pass(es) of calibrated vehicles, " +
                std::to_string(config.min_fast_path_passes) + " needed";
    return e;
  }
  if (n_vehicles >= config.min_distinct_vehicles) {
    e.path = SolvePath::consensus;
    return e;
  }
  e.reason += std::to_string(n_vehicles) + " distinct vehicle(s), " + std::to_string(config.min_distinct_vehicles) +
              " needed (" + std::to_string(e.n_calibrated) + " calibrated)";
  return e;
}

}  // namespace roadfleet
