#pragma once
// Pipeline results -> IDL state samples (and back for calibrations, so the solver can
// restore a CalibrationBook from what it published).
#include <cstdint>
#include <string>
#include <vector>

#include "roadfleet.h"
#include "roadfleet/pipeline/section_solver.h"

namespace roadfleet::services {

/// Parameter names of a model in the order of fleet::VehicleCalibration.parameters:
/// half-car kHalfCarParameterNames; sprung mass m_kg, k_N_per_m.
std::vector<std::string> parameter_names(VehicleModel model);

/// SectionResult (has_profile()) -> fleet::SectionProfile. start_m is the first grid
/// chainage, band_spread_m the per-point spread, band_uncertainty_m its RMS.
fleet::SectionProfile to_dds(const SectionResult& result, std::uint32_t revision, std::int64_t updated_unix_ns);

fleet::VehicleCalibration to_dds(const VehicleCalibration& calibration, std::uint32_t revision,
                                 std::int64_t updated_unix_ns);
/// Throws std::invalid_argument on an unknown model or parameter list that does not match it.
VehicleCalibration from_dds(const fleet::VehicleCalibration& calibration);

}  // namespace roadfleet::services
