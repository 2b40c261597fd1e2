#pragma once
// The operator's known vehicles (vehicles.yaml, docs/formats.md "Vehicle parameters (YAML)"), wired
// the same way for `fleetctl solve --vehicles` and the fleet-solver (fleet_solver.vehicles):
//   - each becomes a fixed, calibrated entry of the CalibrationBook (add_known): it is
//     an anchor of every consensus it takes part in, and its sections can take the fast
//     path;
//   - a half-car's wheelbase D1 + D2 goes to config.known_wheelbase_m, first in the
//     wheelbase precedence (wheelbase.h), so segment_pass places its rear axle with it,
//     over pipeline.yaml's wheelbase_m, a pass header or the estimate.
#include <filesystem>
#include <span>
#include <vector>

#include "roadfleet/pipeline/pipeline_config.h"
#include "roadfleet/pipeline/section_solver.h"
#include "roadfleet/vehicle/vehicle.h"

namespace roadfleet {

/// Adds `vehicles` to `book` and their half-car wheelbases to config.known_wheelbase_m
/// (a later vehicle with the same id replaces an earlier one in both).
void add_known_vehicles(std::span<const Vehicle> vehicles, CalibrationBook& book, PipelineConfig& config);

/// Reads `path` (load_vehicles, vehicle_yaml.h; throws std::runtime_error naming the
/// file and field) and adds its vehicles as above; returns them.
std::vector<Vehicle> load_known_vehicles(const std::filesystem::path& path, CalibrationBook& book,
                                         PipelineConfig& config);

}  // namespace roadfleet
