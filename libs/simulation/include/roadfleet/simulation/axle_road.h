#pragma once
// Road elevation under each axle over time, from a profile and the front axle's chainage
// history. The rear axle follows the front by the wheelbase on the same wheel path.
#include <functional>
#include <span>
#include <vector>

namespace roadfleet {

struct AxleRoadInputs {
  std::vector<double> axle1_m, axle2_m;
};

/// `road(chainage_m)` is the elevation; `direction` is +1 when chainage grows with
/// travel, -1 when the vehicle drives towards lower chainage (rear axle at +wheelbase).
AxleRoadInputs road_under_axles(const std::function<double(double)>& road,
                                std::span<const double> front_chainage_m, double wheelbase_m,
                                int direction = +1);

/// Chainage of the front axle at t = i dt for a speed history v(t) (trapezoidal).
std::vector<double> chainage_from_speed(std::span<const double> speed_mps, double dt_s, double start_m,
                                        int direction = +1);

}  // namespace roadfleet
