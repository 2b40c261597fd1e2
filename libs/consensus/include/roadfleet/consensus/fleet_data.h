#pragma once
// Fleet data prepared once for the consensus search (Keenahan et al. 2019, Sec. 3).
//
// Everything that does not depend on the vehicles' parameters is computed here, once per
// pass: band limit of the measured signals, the body kinematics (integrate_body_kinematics,
// detrended), the common chainage grid that every pass covers with every axle, and for
// every pass and axle the linear-interpolation map from its samples to that grid. A trial
// of the search then only runs the per-axle recursion (axle_profile, Eq. 23-31) and the
// O(n) allocation-free resampling.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "roadfleet/inverse/body_kinematics.h"
#include "roadfleet/inverse/inverse_options.h"
#include "roadfleet/vehicle/vehicle.h"

namespace roadfleet {

/// One recorded pass of one vehicle over the stretch (already map-matched).
struct FleetPassInput {
  std::string vehicle_id;
  VehicleModel model = VehicleModel::sprung_mass;
  double dt_s = 0.0;
  std::vector<double> accel_mps2;        ///< body (CG) vertical acceleration
  std::vector<double> pitch_rate_radps;  ///< half-car only
  std::vector<double> front_chainage_m;  ///< front axle chainage per sample, monotonic (either way)
  /// Half-car: measured axle distance D1 + D2, places the rear axle on the road. The
  /// search's D1, D2 enter the inverse (lever arms) but not this placement.
  double wheelbase_m = 0.0;
};

struct FleetDataOptions {
  /// Band limit, body detrend and settling of the inverse (inverse_options.h). The
  /// settling samples only shorten the stretch a pass covers.
  InverseOptions inverse{};
  double grid_spacing_m = 0.05;
  /// Trimmed from each end of the stretch common to all passes and axles.
  double margin_m = 0.0;
};

/// Grid point j of one axle of one pass, value = (1 - weight) s[hi - 1] + weight s[hi],
/// listed in increasing sample index `hi` (so the recursion can emit grid values as it
/// goes, whichever way the vehicle drives).
struct GridSampleEvent {
  std::uint32_t hi;     ///< sample index of the upper neighbour (>= 1)
  std::uint32_t grid;   ///< grid index
  double weight;        ///< of sample hi
};

struct FleetPassData {
  std::size_t vehicle = 0;  ///< index into FleetData::vehicle_ids
  VehicleModel model = VehicleModel::sprung_mass;
  double dt_s = 0.0;
  int direction = +1;       ///< +1: chainage grows with time
  double wheelbase_m = 0.0;
  BodyKinematics body;      ///< band-limited, integrated, detrended once
  std::vector<double> front_chainage_m, rear_chainage_m;
  std::vector<GridSampleEvent> front_events, rear_events;  ///< one per grid point each
  /// Sprung mass: x and a on the grid, so a trial's profile is x_grid + (m/k) a_grid.
  std::vector<double> x_grid_m, a_grid_mps2;
};

struct FleetData {
  VehicleModel model = VehicleModel::sprung_mass;
  std::vector<std::string> vehicle_ids;  ///< in order of first appearance
  std::vector<FleetPassData> passes;
  NewmarkConstants newmark{};
  double grid_start_m = 0.0, spacing_m = 0.0;
  std::size_t grid_size = 0;

  std::size_t vehicle_count() const { return vehicle_ids.size(); }
  /// Profiles compared by the objective: one per pass (sprung mass) or two (half-car).
  std::size_t profile_count() const { return passes.size() * (model == VehicleModel::half_car ? 2 : 1); }
  std::vector<double> grid_m() const;
};

/// Throws std::invalid_argument (naming the pass and field) on mixed models, size
/// mismatches, non-monotonic chainage, a missing wheelbase, or no common stretch of at
/// least two grid points.
FleetData prepare_fleet_data(std::span<const FleetPassInput> passes, const FleetDataOptions& options = {});

/// prepare_fleet_data of `passes` whose signals (accelerations, pitch rates, dt) and
/// options are those `before` was prepared from, only their chainages changed (the
/// section's alignment): the body kinematics, which do not depend on the chainage, are
/// taken from `before` instead of being integrated again. The same result bit for bit.
FleetData realigned_fleet_data(const FleetData& before, std::span<const FleetPassInput> passes,
                               const FleetDataOptions& options);

}  // namespace roadfleet
