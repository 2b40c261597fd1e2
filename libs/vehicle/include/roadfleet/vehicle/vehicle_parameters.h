#pragma once
// A vehicle's parameters as a flat list of named values, for tables and messages: the
// vehicle YAML names of its model (kHalfCarParameterNames in to_array() order, or
// kSprungMassParameterNames) and the values in the same order.
#include <string>
#include <vector>

#include "roadfleet/vehicle/vehicle.h"

namespace roadfleet {

struct NamedParameters {
  std::vector<std::string> names;
  std::vector<double> values;  ///< same length and order as names
};

/// The parameter names of a model.
std::vector<std::string> vehicle_parameter_names(VehicleModel model);
NamedParameters named_parameters(const Vehicle& vehicle);

}  // namespace roadfleet
