#pragma once
// How far a half-car's parameters lie outside the ranges of road vehicles, per axle, as
// figures that do not depend on the vehicle's scale (the consensus search fixes ms).
//
// Per axle a (front 1, rear 2), with m_a = ms D_other / L the body mass it carries:
//   suspension frequency   f_s = sqrt(Ks_a / m_a) / 2 pi
//   wheel-hop frequency    f_w = sqrt((Ks_a + Kt_a) / mu_a) / 2 pi
//   damping ratio          zeta = Cs_a / (2 sqrt(Ks_a m_a))
//   static tyre deflection d = g (m_a + mu_a) / Kt_a
//   unsprung mass ratio    mu_a / m_a
// and for the body, the pitch dynamic index Is / (ms D1 D2): 1 when the body's pitch and
// bounce decouple over the axles; 0.8-1.2 for cars and most buses and trucks.
// The ranges are wide textbook bounds for cars, vans, buses and trucks (Gillespie,
// Fundamentals of Vehicle Dynamics, ch. 5: ride frequencies about 1-1.5 Hz for cars, up
// to 2-3 Hz for trucks; wheel hop 10-15 Hz; tyres deflect a few cm under static load;
// unsprung masses a tenth of the load they carry) widened to hold the paper's Table 1
// truck varied by +-30 % in every parameter, whose corners reach f_s 0.73 Hz, zeta 0.044,
// d 11.2 cm, mu_a / m_a 0.037 and a dynamic index of 0.33-3.9 (docs/decisions.md D31).
//
// Why: the fleet consensus cannot see a parameter set under which every vehicle's profile
// is amplified alike (fleet_objective.h). On mixed fleets the search found such sets
// (campaign matrix seed 167: suspension frequencies 0.4-0.9 Hz, static tyre deflections
// 6-23 cm, unsprung masses ~0, IRI 4-40 x the truth); no road vehicle looks like that.
#include <array>

#include "roadfleet/vehicle/half_car.h"

namespace roadfleet {

struct PlausibleRange {
  double min = 0.0, max = 0.0;
};

struct PlausibleHalfCarRanges {
  PlausibleRange suspension_frequency_hz{0.6, 4.0};
  PlausibleRange wheel_hop_frequency_hz{4.0, 30.0};
  PlausibleRange damping_ratio{0.03, 2.0};
  PlausibleRange static_tyre_deflection_m{0.005, 0.12};
  PlausibleRange unsprung_mass_ratio{0.03, 0.6};
  PlausibleRange pitch_dynamic_index{0.2, 5.0};
};

/// Five figures per axle above, front axle first, then the dynamic index.
inline constexpr std::size_t kPlausibilityFigures = 11;

/// Per figure, ln(value / max) where above the range, ln(value / min) where below, 0
/// inside; order: for the front then the rear axle, f_s, f_w, zeta, d, mu_a / m_a; last
/// Is / (ms D1 D2).
/// Non-positive masses or stiffnesses give +inf or -inf entries.
std::array<double, kPlausibilityFigures> plausibility_excess(const HalfCarParameters& p,
                                                             const PlausibleHalfCarRanges& ranges = {});

}  // namespace roadfleet
