#pragma once
// A vehicle of the fleet: identity and the parameters of one of the two models.
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "roadfleet/vehicle/half_car.h"
#include "roadfleet/vehicle/sprung_mass.h"

namespace roadfleet {

enum class VehicleModel { sprung_mass, half_car };

/// "sprung_mass" / "half_car", the spelling of the files (docs/formats.md).
std::string_view to_string(VehicleModel m);
/// Inverse of to_string; std::nullopt for anything else.
std::optional<VehicleModel> parse_vehicle_model(std::string_view s);

struct Vehicle {
  std::string vehicle_id;
  std::variant<SprungMassParameters, HalfCarParameters> parameters;

  VehicleModel model() const {
    return std::holds_alternative<HalfCarParameters>(parameters) ? VehicleModel::half_car
                                                                 : VehicleModel::sprung_mass;
  }
};

}  // namespace roadfleet
