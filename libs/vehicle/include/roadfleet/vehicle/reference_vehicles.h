#pragma once
// The paper's reference vehicles (config/paper/keenahan2019.yaml): the sprung mass of
// Figure 3 and the half-car of Table 1. Fleets of the simulator are drawn around them.
#include "roadfleet/vehicle/half_car.h"
#include "roadfleet/vehicle/sprung_mass.h"

namespace roadfleet {

inline constexpr SprungMassParameters kFigure3SprungMass{15000, 3.5e6};
inline constexpr HalfCarParameters kTable1HalfCar{16200, 93457, 700, 1100, 4.0e5, 1.0e6,
                                                  1.0e4, 2.0e4, 1.75e6, 3.5e6, 2.375, 2.375};

}  // namespace roadfleet
