#pragma once
// Profile-store records (store/profile_store.h) as exports: what `fleetctl export` writes
// of the latest revisions (fleet::SectionProfile reaches here through
// services::to_record, so no DDS is needed to export).
//
// Section: the profile on chainage start_m + k * spacing_m, pass_spread_m as spread_m,
// pass_spread_rms_m, revision and updated_unix_ns as stored; no status, pass profiles,
// Gd(n0), objective, solve time or offsets (the store does not keep them). A record with
// no elevations has no profile (IRI and class absent).
// Vehicle: parameters by name as stored; `known` absent.
#include "roadfleet/export/section_export.h"
#include "roadfleet/store/profile_store.h"

namespace roadfleet {

SectionExport to_section_export(const SectionProfileRecord& record);
VehicleExport to_vehicle_export(const VehicleCalibrationRecord& record);

}  // namespace roadfleet
