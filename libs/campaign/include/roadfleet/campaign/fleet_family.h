#pragma once
// Fleets of a campaign, drawn at random per family (the fleet axis of the campaign matrix).
//
//  - paper_table4: the six half-cars of the paper's Table 4 (config/paper/keenahan2019.yaml
//    half_car_fleet_table4; D1 = D2 = 2.375 m). Vehicle i is Table 4's vehicle i mod 6;
//    beyond the sixth, every parameter but D1, D2 is scaled by U(0.95, 1.05).
//  - table1_spread30: the paper's Table 1 half-car with every one of its 12 parameters
//    (D1, D2 included: wheelbase 3.3-6.2 m) scaled by U(0.7, 1.3).
//  - mixed: cars, vans, buses and two-axle rigid trucks (probabilities 0.3, 0.25, 0.25,
//    0.2) as half-cars (each axle's two wheels lumped), parameters drawn in the ranges of
//    MixedVehicleRanges below; wheelbases 2.5-7 m overall.
//  - sprung_mass: the paper's Figure 3 sprung mass (15 t, 3.5 MN/m) scaled by U(0.7, 1.3).
//
// Mixed-fleet parameters are derived from what is published per vehicle type, not
// drawn independently, so that every vehicle is physically consistent:
//  - axle static loads from the centre of gravity: front share ms D2 / L, rear ms D1 / L;
//  - suspension stiffness from the body ("ride") frequency of each axle on its share,
//    Ks = (2 pi f)^2 * share: cars 1.0-1.5 Hz (rear ~10 % above front, "flat ride"), vans
//    1.2-1.8 Hz, buses on air suspension 1.0-1.6 Hz, trucks on steel leaf springs
//    1.5-2.5 Hz (Gillespie 1992, Fundamentals of Vehicle Dynamics, ch. 5; Cebon 1999,
//    Handling Vehicle Dynamics: the Table 1 truck itself is 1.1 / 1.8 Hz);
//  - damping from a damping ratio on the same share, Cs = 2 zeta sqrt(Ks share): cars and
//    vans 0.2-0.4, buses 0.15-0.35, trucks 0.08-0.3 (Table 1: 0.09 / 0.14);
//  - pitch inertia from the dynamic index DI = Is / (ms D1 D2) in 0.8-1.2 (Gillespie:
//    close to 1 for road vehicles; Table 1 gives 1.02);
//  - unsprung masses and tyre stiffnesses per axle from typical wheel/axle masses and
//    tyre rates (passenger tyre ~200 kN/m, truck tyre ~0.8-1 MN/m, twin rear tyres).
#include <cstddef>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "roadfleet/vehicle/half_car.h"
#include "roadfleet/vehicle/vehicle.h"

namespace roadfleet {

enum class FleetFamily { paper_table4, table1_spread30, mixed, sprung_mass };
std::string_view to_string(FleetFamily f);
/// Throws std::invalid_argument quoting the text unless it is one of the to_string names.
FleetFamily parse_fleet_family(std::string_view text);

/// Range [min, max] of one parameter.
struct ParameterRange {
  double min = 0.0, max = 0.0;
};

/// One vehicle type of the mixed fleet (half-car, per axle = both wheels).
struct VehicleTypeRanges {
  std::string kind;                 ///< car, van, bus, truck: the vehicle id prefix
  ParameterRange ms_kg, wheelbase_m;
  ParameterRange front_cg_fraction; ///< D1 / wheelbase
  ParameterRange front_frequency_hz, rear_frequency_hz, damping_ratio, dynamic_index;
  ParameterRange mu1_kg, mu2_kg, Kt1_N_per_m, Kt2_N_per_m;
};

/// The four types of the mixed family (header comment), in the order car, van, bus, truck.
const std::vector<VehicleTypeRanges>& mixed_vehicle_types();

/// Half-car of one type, every quantity uniform in its range.
HalfCarParameters draw_vehicle_of_type(const VehicleTypeRanges& type, std::mt19937_64& rng);

/// The paper's Table 4 fleet, in table order.
const std::vector<HalfCarParameters>& paper_table4_fleet();

/// n vehicles of the family; ids "<kind>-NN" from 01 (kind: veh for the paper families,
/// car/van/bus/truck for mixed, sm for sprung mass). Every vehicle passes validate().
std::vector<Vehicle> draw_fleet(FleetFamily family, std::size_t n, std::mt19937_64& rng);

}  // namespace roadfleet
