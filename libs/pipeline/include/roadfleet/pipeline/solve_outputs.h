#pragma once
// `fleetctl solve` results as exports (export/section_export.h) and their files
// (export/export_files.h: docs/formats.md "Offline solve", the same files `fleetctl export`
// writes from the profile store).
//
// Section: the reported stretch (SectionResult::reported_start_m/_end_m), status, counts,
// vehicle ids, objective, solve time and alignment offsets always; with a profile
// (has_profile()) also IRI, the consensus, spread, each pass's profile, Gd(n0), the RMS
// spread (pass_spread_rms_m) and the ISO 8608 class when Gd(n0) is finite.
// Vehicle: the model's parameters by their vehicle YAML names (half-car
// kHalfCarParameterNames; sprung mass m_kg, k_N_per_m), n_sections, objective, known.
#include <filesystem>
#include <vector>

#include "roadfleet/export/export_files.h"  // also section_file_stem, for readers of these files
#include "roadfleet/export/section_export.h"
#include "roadfleet/geo/road_network.h"
#include "roadfleet/pipeline/section_solver.h"

namespace roadfleet {

SectionExport to_section_export(const SectionResult& result);
VehicleExport to_vehicle_export(const VehicleCalibration& calibration);

/// Every section of the report (its order) and every calibration of the book, written
/// into OUT with write_export (sections.geojson from `net`).
ExportSummary write_solve_outputs(const std::filesystem::path& out, const RoadNetwork& net, const SolveReport& report,
                                  const CalibrationBook& book);

}  // namespace roadfleet
