#pragma once
// Independent forward model: exact discretisation of the continuous state-space system
//   z' = A z + G r,  z = [x; v],  A = [0 I; -M^-1 K  -M^-1 C],  G = [0; M^-1 B]
// with a first-order hold on the road input (r linear in time within a step):
//   z[n+1] = Phi z[n] + Gamma0 r[n] + Gamma1 (r[n+1] - r[n])
// where Phi, Gamma0, Gamma1 are blocks of the matrix exponential of the augmented
// matrix [[A dt, G dt, 0], [0, 0, I], [0, 0, 0]]. Exact for piecewise-linear input, so
// it shares no approximation with Newmark; accelerations are M^-1 (B r - C v - K x).
#include <span>

#include "roadfleet/simulation/response.h"
#include "roadfleet/vehicle/half_car.h"
#include "roadfleet/vehicle/sprung_mass.h"

namespace roadfleet {

SprungMassResponse simulate_sprung_mass_exact(const SprungMassParameters& p, std::span<const double> road_m,
                                              double dt_s, double y0_m = 0.0, double v0_mps = 0.0);

HalfCarResponse simulate_half_car_exact(const HalfCarParameters& p, std::span<const double> road_axle1_m,
                                        std::span<const double> road_axle2_m, double dt_s,
                                        const HalfCarState& initial = {});

}  // namespace roadfleet
