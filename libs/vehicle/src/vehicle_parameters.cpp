#include "roadfleet/vehicle/vehicle_parameters.h"

namespace roadfleet {

std::vector<std::string> vehicle_parameter_names(VehicleModel model) {
  if (model == VehicleModel::half_car) return {kHalfCarParameterNames.begin(), kHalfCarParameterNames.end()};
  return {kSprungMassParameterNames.begin(), kSprungMassParameterNames.end()};
}

NamedParameters named_parameters(const Vehicle& vehicle) {
  NamedParameters p{vehicle_parameter_names(vehicle.model()), {}};
  if (const auto* hc = std::get_if<HalfCarParameters>(&vehicle.parameters)) {
    const auto a = to_array(*hc);
    p.values.assign(a.begin(), a.end());
  } else {
    const auto& sm = std::get<SprungMassParameters>(vehicle.parameters);
    p.values = {sm.m_kg, sm.k_N_per_m};
  }
  return p;
}

}  // namespace roadfleet
