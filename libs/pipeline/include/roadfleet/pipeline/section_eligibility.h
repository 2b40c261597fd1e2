#pragma once
// Whether and how a section can be solved from the segments that cover it: the one rule
// that `solve_section` and the fleet-solver service's scheduling both apply.
//
//  - One model per consensus: when half-cars and sprung masses both cover the section,
//    the model with more distinct vehicles is kept (ties: half-car).
//  - Fast path: every kept vehicle calibrated (CalibrationBook::is_calibrated, same
//    model) and config.fast_path, from at least config.min_fast_path_passes passes
//    (one pass's chainage errs by ~0.5 m with 3 m GPS and its noise is not averaged).
//  - Consensus: otherwise, at least config.min_distinct_vehicles distinct vehicles;
//    calibrated ones anchor the search.
//  - Otherwise not enough data, with the reason.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "roadfleet/pipeline/calibration_book.h"
#include "roadfleet/pipeline/pass_segment.h"
#include "roadfleet/pipeline/pipeline_config.h"

namespace roadfleet {

enum class SolvePath {
  consensus,    ///< CE / least-squares consensus over the vehicles (uncalibrated ones searched)
  fast_path,    ///< every vehicle calibrated: direct inverse and mean, no search
  not_enough,   ///< too few vehicles or passes: no profile
};

struct SectionEligibility {
  SolvePath path = SolvePath::not_enough;
  VehicleModel model = VehicleModel::half_car;  ///< the model solved
  std::vector<std::string> vehicle_ids;         ///< distinct, order of first appearance, of `model`
  std::vector<bool> calibrated;                 ///< per vehicle_ids
  std::size_t n_calibrated = 0;
  std::size_t n_passes = 0;                     ///< segments of `model`
  bool mixed_models = false;                    ///< segments of the other model were dropped
  /// Why the section is not solvable (not_enough), or the dropped-model note; empty otherwise.
  std::string reason;
};

/// `segments` are those of one section (any order). Never throws.
SectionEligibility decide_section_eligibility(std::span<const PassSegment> segments, const CalibrationBook& book,
                                              const PipelineConfig& config);

}  // namespace roadfleet
