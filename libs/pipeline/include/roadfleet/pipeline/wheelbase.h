#pragma once
// Where a half-car pass's wheelbase L = D1 + D2 comes from. It places the rear axle one
// wheelbase behind the front (segment_pass, the consensus); a wrong L moves the rear
// axle's profile by the error (a metre on fleets of 3.8-5.9 m with the 4.75 m default).
//
// Precedence, first found wins:
//   1. known_vehicle     the operator's vehicles.yaml (config.known_wheelbase_m, filled by
//                        add_known_vehicles, known_vehicles.h): measured, fixed;
//   2. vehicle_config    config.wheelbase_m[vehicle_id] (pipeline.yaml);
//   3. pass_header       Pass::wheelbase_m (`# wheelbase_m=` of fleet-pass/1, fleet::Pass),
//                        what the vehicle's own agent was configured with;
//   4. vehicle_estimate  config.estimated_wheelbase_m[vehicle_id]: median of the estimates
//                        over all the vehicle's passes (solve_offline fills it,
//                        with_vehicle_wheelbase_estimates), or what the fleet's check
//                        (fleet_wheelbase.h) set: solve_offline's correction, the
//                        fleet-solver's corrected or confirmed wheelbase;
//   5. pass_estimate     estimated from this pass alone (wheelbase_estimate.h), when valid;
//   6. default_value     config.default_wheelbase_m.
// 4 and 5 only with config.wheelbase_estimate.enabled. A given wheelbase (1-3) that
// differs from the estimate (4, else 5) by more than wheelbase_estimate.disagreement
// (relative) is kept and reported: a wrong vehicles.yaml or agent setting is the likelier
// cause than the road, but only the operator can tell.
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "roadfleet/passfile/pass.h"
#include "roadfleet/pipeline/pipeline_config.h"
#include "roadfleet/pipeline/wheelbase_estimate.h"

namespace roadfleet {

enum class WheelbaseSource { known_vehicle, vehicle_config, pass_header, vehicle_estimate, pass_estimate, default_value };

std::string_view to_string(WheelbaseSource source);
/// The wheelbase comes from outside the data (vehicles.yaml, the pipeline config, the
/// pass header): estimates only check it.
bool is_given(WheelbaseSource source);

struct WheelbaseChoice {
  double wheelbase_m = 0.0;
  WheelbaseSource source = WheelbaseSource::default_value;
  /// Set when a given wheelbase disagrees with the estimate (names vehicle, both values
  /// and the source); empty otherwise.
  std::string warning;
};

/// The precedence above for one half-car pass, with `pass_estimate` already computed
/// (or null). No warning.
WheelbaseChoice resolve_wheelbase(const PipelineConfig& config, const Pass& pass,
                                  const WheelbaseEstimate* pass_estimate = nullptr);

/// What segment_pass uses: the pass is estimated (estimate_pass_wheelbase with
/// config.consensus.half_car_initial) when the estimate is enabled and there is no
/// vehicle estimate for it (solve_offline checked those per vehicle), and the warning
/// is set as described above.
WheelbaseChoice choose_pass_wheelbase(const PipelineConfig& config, const Pass& pass);

/// `config` with estimated_wheelbase_m set for every half-car vehicle of `passes` that
/// has a valid estimate (estimate_vehicle_wheelbases). Appends to *warnings, once per
/// vehicle, a given wheelbase (known, configured, or a pass header) disagreeing with
/// the vehicle's estimate. Unchanged config when the estimate is disabled.
PipelineConfig with_vehicle_wheelbase_estimates(const PipelineConfig& config, std::span<const Pass> passes,
                                                std::vector<std::string>* warnings = nullptr);

}  // namespace roadfleet
