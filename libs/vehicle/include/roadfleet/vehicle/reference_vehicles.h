#pragma once
// The paper's reference vehicles (config/paper/keenahan2019.yaml): the sprung mass of
// Figure 3 and the half-car of Table 1. Fleets of the simulator are drawn around them.
#include "roadfleet/vehicle/half_car.h"
#include "roadfleet/vehicle/sprung_mass.h"

namespace roadfleet {

inline constexpr SprungMassParameters kFigure3SprungMass{15000, 3.5e6};
inline constexpr HalfCarParameters kTable1HalfCar{16200, 93457, 700, 1100, 4.0e5, 1.0e6,
                                                  1.0e4, 2.0e4, 1.75e6, 3.5e6, 2.375, 2.375};

/// Nominal vehicles of the other kinds a road fleet has, as half-cars (each axle's two
/// wheels lumped), for starting the consensus search near each vehicle's kind
/// (ConsensusOptions::half_car_start_templates); the Table 1 truck is the fourth kind.
/// From published per-type figures (Gillespie 1992, Fundamentals of Vehicle Dynamics,
/// ch. 5): body (ride) frequency f on each axle's static share ms D_other / L,
/// Ks = (2 pi f)^2 share; damping ratio zeta, Cs = 2 zeta sqrt(Ks share); pitch
/// inertia Is = DI ms D1 D2 with dynamic index DI = 1; tyre rates per axle.
///   car  1.4 t, L 2.7 m, f 1.2 / 1.3 Hz, zeta 0.3, tyres 2 x 200 kN/m
///   van  2.5 t, L 3.5 m, f 1.5 / 1.6 Hz, zeta 0.3, tyres 2 x 250 kN/m
///   bus  12 t,  L 6.0 m, f 1.2 / 1.3 Hz (air), zeta 0.25, tyres 2 / 4 x 800 kN/m
inline constexpr HalfCarParameters kNominalCar{1400, 2464, 80, 70, 4.72e4, 3.80e4,
                                               3760, 2790, 4.0e5, 4.0e5, 1.1, 1.6};
inline constexpr HalfCarParameters kNominalVan{2500, 7600, 110, 150, 1.205e5, 1.155e5,
                                               7670, 6900, 5.0e5, 5.0e5, 1.6, 1.9};
inline constexpr HalfCarParameters kNominalBus{12000, 103680, 600, 1000, 2.729e5, 4.804e5,
                                               18100, 29400, 1.6e6, 3.2e6, 3.6, 2.4};

}  // namespace roadfleet
