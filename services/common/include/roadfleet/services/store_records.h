#pragma once
// IDL state samples <-> profile-store records (libs/store), field for field. The bounding
// box of a record is not part of the IDL: to_record leaves it empty.
#include "roadfleet.h"
#include "roadfleet/store/profile_store.h"

namespace roadfleet::services {

SectionProfileRecord to_record(const fleet::SectionProfile& sample);
fleet::SectionProfile to_dds(const SectionProfileRecord& record);

VehicleCalibrationRecord to_record(const fleet::VehicleCalibration& sample);
fleet::VehicleCalibration to_dds(const VehicleCalibrationRecord& record);

/// Why a received sample cannot be stored, or empty if it can: empty key, direction not
/// fwd/rev, non-finite numbers, end_m < start_m, spacing_m <= 0 with elevations,
/// pass_spread_m neither empty nor as long as elevations_m, names/values of different
/// lengths. The message names the field.
std::string validate(const fleet::SectionProfile& sample);
std::string validate(const fleet::VehicleCalibration& sample);

}  // namespace roadfleet::services
