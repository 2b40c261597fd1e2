#pragma once
// From map-matched passes to per-section profiles: the core shared by `fleetctl solve`
// and the fleet-solver service.
//
//  1. segment_pass: map matching (geo/map_matching.h) gives every sample of a pass a
//     front-axle chainage; the pass is cut per section it covers, keeping up to
//     section_margin_m on each side, so the inverse's settling and the filter edges fall
//     outside the section. A segment must cover the section plus min_coverage_margin_m.
//  2. solve_section, per section, in stages with a header each:
//     - section_eligibility.h: consensus, fast path (every vehicle calibrated) or not
//       enough data, with the reason;
//     - section_alignment.h: each segment's profile, inverted with the vehicle's
//       calibration or the fleet's nominal vehicle, registered to the others by
//       cross-correlation; the fleet's mean GPS offset is the datum;
//     - consensus (consensus/fleet_consensus.h: searched on the calibration band,
//       calibrated vehicles as anchors) or the fast path (direct inverse with the known
//       parameters, mean of the profiles);
//     - section_report.h: drift removal, the profile on the section, IRI, ISO 8608 class.
//     The estimates for uncalibrated vehicles are returned; the caller merges them into
//     its CalibrationBook (calibration_book.h).
//  3. solve_offline: every section with data, in an order that lets calibrations carry:
//     sections with the most distinct vehicles first.
//
// The inverse runs on the segment's samples (section plus margins): the consensus builds
// its own band-limited, detrended body kinematics from FleetPassInput, and the fast path
// uses the same preparation so both paths see identical data. The body detrend over a
// 140 m segment (quadratic in time) acts at wavelengths of the segment length, far
// longer than the IRI band (see drift_removal.h for the 100 m cut-off).
#include <chrono>
#include <cstddef>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "roadfleet/geo/map_matching.h"
#include "roadfleet/geo/road_network.h"
#include "roadfleet/passfile/pass.h"
#include "roadfleet/pipeline/calibration_book.h"
#include "roadfleet/pipeline/pass_segment.h"
#include "roadfleet/pipeline/pipeline_config.h"
#include "roadfleet/pipeline/section_result.h"

namespace roadfleet {

/// Map matches the pass and cuts it into segments, one per section it covers (in time
/// order). A half-car's wheelbase is choose_pass_wheelbase's (wheelbase.h: known vehicle
/// > config > pass header > estimate > default). Problems that do not stop the pass (no
/// span, section only partly covered, a given wheelbase disagreeing with the estimate)
/// are appended to *warnings. Throws std::invalid_argument if the pass has no GPS fix.
std::vector<PassSegment> segment_pass(const RoadNetwork& net, const Pass& pass, const PipelineConfig& config,
                                      std::vector<std::string>* warnings = nullptr);
/// Same with a projector built once for many passes.
std::vector<PassSegment> segment_pass(const NetworkProjector& projector, const Pass& pass,
                                      const PipelineConfig& config, std::vector<std::string>* warnings = nullptr);

/// Solves one section from the segments that cover it (segments of other sections are
/// ignored): eligibility (section_eligibility.h), alignment (section_alignment.h),
/// consensus (solve_fleet_consensus) or fast path, report (section_report.h). The book is
/// only read; the new estimates are in SectionResult::calibrations for the caller to
/// merge (merge_calibrations). Never throws for data problems: status SectionStatus::error and
/// message instead.
SectionResult solve_section(const Section& section, std::span<const PassSegment> segments,
                            const CalibrationBook& book, const PipelineConfig& config);

/// Progress of solve_offline: sections done of total, the section just finished.
using SolveProgress = std::function<void(std::size_t done, std::size_t total, const std::string& section_id)>;

struct SolveReport {
  /// Sections with at least one segment, in network order (RoadNetwork::all_sections).
  std::vector<SectionResult> sections;
  /// From map matching / segmenting, prefixed by pass id; wheelbase notes per vehicle
  /// (wheelbase.h), prefixed by `vehicle <id>`.
  std::vector<std::string> warnings;
  std::size_t passes = 0;             ///< passes given
  std::size_t passes_matched = 0;     ///< passes that produced at least one segment
  std::size_t segments = 0;
  /// Per half-car vehicle with segments: the wheelbase its rear axle was placed with
  /// (after the fleet's check, fleet_wheelbase.h).
  std::map<std::string, double> wheelbase_m;
  double seconds = 0.0;
};

/// Groups segments by section id.
std::map<std::string, std::vector<PassSegment>> group_by_section(std::vector<PassSegment> segments);

/// Order in which solve_offline solves sections: most distinct vehicles first, then most
/// passes, then network order; so vehicles are calibrated on the best covered sections
/// and reused (anchors or fast path) on the others.
std::vector<std::string> calibration_order(const RoadNetwork& net,
                                           const std::map<std::string, std::vector<PassSegment>>& by_section);

/// solve_offline's segments of every pass, by section, and the wheelbases they are placed
/// with: half-car wheelbases estimated per vehicle over all its passes
/// (with_vehicle_wheelbase_estimates, wheelbase.h), then checked against the fleet's road
/// (correct_wheelbases_by_fleet, fleet_wheelbase.h: corrected, cut again, confirmed or put
/// back). `config` gets the estimates and corrections;
/// rep gets the warnings, passes, passes_matched, segments and wheelbase_m.
std::map<std::string, std::vector<PassSegment>> segment_passes(const RoadNetwork& net, const std::vector<Pass>& passes,
                                                                PipelineConfig& config, SolveReport& rep);

/// segment_passes (wheelbase disagreements go to the warnings), then every section solved
/// in calibration_order.
SolveReport solve_offline(const RoadNetwork& net, const std::vector<Pass>& passes, const PipelineConfig& config,
                          CalibrationBook& book, const SolveProgress& progress = {});

}  // namespace roadfleet
