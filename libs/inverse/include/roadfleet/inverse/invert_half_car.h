#pragma once
// Direct-integration inverse of the 4-DOF half-car (Eq. 17-31).
//
// 1. Body kinematics from the IMU (body_kinematics.h, Eq. 18-22).
// 2. The bounce and pitch rows of Eq. 3 give the two suspension forces
//    F_i = Ks_i (z_i - yu_i) + Cs_i (z_i' - yu_i'), z_1 = ys + D1 theta, z_2 = ys - D2 theta:
//        ms ys'' = -F1 - F2,   Is theta'' = -D1 F1 + D2 F2
//    =>  F1 = -(Is theta'' + D2 ms ys'') / (D1 + D2)                    (Eq. 23-24)
//        F2 =  (Is theta'' - D1 ms ys'') / (D1 + D2)   (the rear axle by the same
//        elimination with the roles of D1 and D2 exchanged, which the paper leaves out)
// 3. Each axle's suspension law is a first-order equation for yu_i:
//        Ks_i yu_i + Cs_i yu_i' = Ks_i z_i + Cs_i z_i' - F_i
//    solved step by step with the Newmark relations for yu_i, yu_i', yu_i'' (Eq. 25-29).
// 4. The axle row of Eq. 3 gives the road: r_i = yu_i + (mu_i yu_i'' - F_i) / Kt_i (Eq. 30-31).
//
// Invariance: scaling every mass, inertia, stiffness and damping by the same factor
// scales every F_i and leaves yu_i and r_i unchanged, so a fleet search cannot see that
// scale (see libs/consensus).
#include <span>
#include <vector>

#include "roadfleet/inverse/body_kinematics.h"
#include "roadfleet/inverse/inverse_options.h"
#include "roadfleet/vehicle/half_car.h"

namespace roadfleet {

/// What one axle's profile depends on: F = force_per_pitch_acc theta'' + force_per_bounce_acc ys''
/// and the attachment point z = ys + lever_m theta (lever +D1 front, -D2 rear).
struct AxleInverseCoefficients {
  double lever_m;
  double force_per_pitch_acc;   ///< -Is/L front, +Is/L rear
  double force_per_bounce_acc;  ///< -D2 ms/L front, -D1 ms/L rear
  double Ks_N_per_m, Cs_Ns_per_m, mu_kg, Kt_N_per_m;
};

AxleInverseCoefficients front_axle_coefficients(const HalfCarParameters& p);
AxleInverseCoefficients rear_axle_coefficients(const HalfCarParameters& p);

/// Initial state of one axle; when absent the suspension is taken as quasi-static at
/// the first sample (Cs (z' - yu') = 0, yu'' = z''), an error that decays with Cs/Ks.
struct AxleInitialState {
  double y_m = 0.0, v_mps = 0.0, a_mps2 = 0.0;
};

/// Steps 3-4 for one axle from precomputed body kinematics; out_m has the body's length.
/// Allocation-free: this is the inner loop of the fleet search.
void axle_profile(const BodyKinematics& body, const AxleInverseCoefficients& c, NewmarkConstants newmark,
                  std::span<double> out_m, const AxleInitialState* initial = nullptr);

struct HalfCarInitialState {
  BodyInitialState body;
  AxleInitialState axle1, axle2;
};

struct AxleProfiles {
  /// Road under the front / rear axle, per sample; NaN while the inverse settles.
  std::vector<double> axle1_m, axle2_m;
};

AxleProfiles invert_half_car(const HalfCarParameters& p, std::span<const double> accel_mps2,
                             std::span<const double> pitch_rate_radps, double dt_s, const InverseOptions& options = {},
                             const HalfCarInitialState* initial = nullptr);

}  // namespace roadfleet
