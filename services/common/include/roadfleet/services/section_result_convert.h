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

/// fleet::SectionProfile.flags: the flags joined with ';' (empty: none), and back
/// (empty items dropped).
std::string join_flags(const std::vector<std::string>& flags);
std::vector<std::string> split_flags(const std::string& text);

/// SectionResult (has_profile()) -> fleet::SectionProfile. start_m is the first grid
/// chainage, pass_spread_m the per-point spread, pass_spread_rms_m its RMS,
/// iri_low/high_m_per_km the IRI's 90 % interval, flags joined.
fleet::SectionProfile to_dds(const SectionResult& result, std::uint32_t revision, std::int64_t updated_unix_ns);

fleet::VehicleCalibration to_dds(const VehicleCalibration& calibration, std::uint32_t revision,
                                 std::int64_t updated_unix_ns);
/// Throws std::invalid_argument on an unknown model or parameter list that does not match it.
VehicleCalibration from_dds(const fleet::VehicleCalibration& calibration);

}  // namespace roadfleet::services
