#pragma once
// What the agent knows of its own vehicle and stamps on every pass it spools, so the
// fleet-solver gets it with the data (fleet-pass/1 header, fleet::Pass field):
//   vehicle_agent.wheelbase_m (--wheelbase-m)   half-car D1 + D2, metres; 0 or absent: unknown.
// The configured value describes the vehicle as it is now, so it replaces a different
// one a source file carries (reported); a sprung-mass pass carries none. The solver
// weighs it against its other sources (pipeline/wheelbase.h: below the operator's
// vehicles.yaml and pipeline.yaml, above the estimate from the data).
#include <optional>
#include <string>

#include "roadfleet/passfile/pass.h"

namespace roadfleet::services {

struct VehicleSettings {
  std::optional<double> wheelbase_m;
};

/// Checks the settings (wheelbase within the pass file's accepted range); throws
/// std::invalid_argument naming `source` and the key otherwise.
void validate(const VehicleSettings& settings, const std::string& source);

/// Stamps the settings on `pass`; returns a note when it replaced a different header
/// value (empty otherwise).
std::string apply_vehicle_settings(const VehicleSettings& settings, Pass& pass);

}  // namespace roadfleet::services
