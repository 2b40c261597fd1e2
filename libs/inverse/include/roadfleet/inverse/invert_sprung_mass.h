#pragma once
// Direct-integration inverse of the sprung mass (Eq. 10-16). Eq. 1 solved for the road,
//     r = y + (m / k) y''
// with y from the Newmark integration of the measured acceleration: the profile is
// linear in the single group m/k, which is all a fleet search can identify.
#include <span>
#include <vector>

#include "roadfleet/inverse/body_kinematics.h"
#include "roadfleet/inverse/inverse_options.h"
#include "roadfleet/vehicle/sprung_mass.h"

namespace roadfleet {

/// Road elevation under the wheel at every sample.
std::vector<double> invert_sprung_mass(const SprungMassParameters& p, std::span<const double> accel_mps2, double dt_s,
                                       const InverseOptions& options = {}, const BodyInitialState& initial = {});

/// Same from precomputed kinematics, for the fleet search: out[i] = x[i] + m_over_k a[i].
void sprung_mass_profile(const BodyKinematics& body, double m_over_k_s2, std::span<double> out_m);

}  // namespace roadfleet
