#include "roadfleet/pipeline/known_vehicles.h"

#include "roadfleet/vehicle/vehicle_yaml.h"

namespace roadfleet {

void add_known_vehicles(std::span<const Vehicle> vehicles, CalibrationBook& book, PipelineConfig& config) {
  for (const Vehicle& v : vehicles) {
    book.add_known(v);
    if (const auto* hc = std::get_if<HalfCarParameters>(&v.parameters))
      config.known_wheelbase_m.insert_or_assign(v.vehicle_id, hc->wheelbase_m());
    else
      config.known_wheelbase_m.erase(v.vehicle_id);
  }
}

std::vector<Vehicle> load_known_vehicles(const std::filesystem::path& path, CalibrationBook& book,
                                         PipelineConfig& config) {
  std::vector<Vehicle> vehicles = load_vehicles(path);
  add_known_vehicles(vehicles, book, config);
  return vehicles;
}

}  // namespace roadfleet
