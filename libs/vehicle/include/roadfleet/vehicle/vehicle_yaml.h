#pragma once
// Vehicle parameter YAML (docs/formats.md): one vehicle per document, or a list under
// `vehicles:`. Errors name the file, the vehicle and the field.
#include <filesystem>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "roadfleet/vehicle/vehicle.h"

namespace roadfleet {

/// Parses one vehicle mapping; `context` (file name, list index) prefixes error messages.
/// Throws std::runtime_error on a missing or non-numeric field and on invalid values.
Vehicle vehicle_from_yaml(const YAML::Node& node, const std::string& context);
YAML::Node vehicle_to_yaml(const Vehicle& v);

/// Every vehicle in the file (single mapping or `vehicles:` list).
std::vector<Vehicle> load_vehicles(const std::filesystem::path& path);
void save_vehicles(const std::filesystem::path& path, const std::vector<Vehicle>& vehicles);

}  // namespace roadfleet
