#pragma once
// Coupled vehicle-road forward problem integrated with Newmark-beta (Eq. 10): the data
// generator whose exact algebraic inverse is the direct integration of libs/inverse.
//   M a[n+1] + C v[n+1] + K x[n+1] = B r[n+1]  with v, x from the Newmark relations,
// solved for a[n+1] with the effective mass M + gamma dt C + beta dt^2 K.
// Road inputs are the elevations under each wheel at every time step, so any speed
// history (constant or varying) is handled by the caller's chainage-to-time mapping.
#include <span>

#include "roadfleet/simulation/response.h"
#include "roadfleet/vehicle/half_car.h"
#include "roadfleet/vehicle/newmark.h"
#include "roadfleet/vehicle/sprung_mass.h"

namespace roadfleet {

/// Body starts at y0, v0; the first acceleration follows from Eq. 1 at r[0].
SprungMassResponse simulate_sprung_mass_newmark(const SprungMassParameters& p, std::span<const double> road_m,
                                                double dt_s, NewmarkConstants newmark, double y0_m = 0.0,
                                                double v0_mps = 0.0);

HalfCarResponse simulate_half_car_newmark(const HalfCarParameters& p, std::span<const double> road_axle1_m,
                                          std::span<const double> road_axle2_m, double dt_s,
                                          NewmarkConstants newmark, const HalfCarState& initial = {});

/// Static equilibrium of the half-car on road elevations r1, r2 (K x = B r, v = 0).
HalfCarState half_car_static_state(const HalfCarParameters& p, double r1_m, double r2_m);

}  // namespace roadfleet
