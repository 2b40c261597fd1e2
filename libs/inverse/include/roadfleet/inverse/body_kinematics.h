#pragma once
// Body motion of the vehicle from its IMU, by the Newmark relations of Eq. 10 used as
// integrators and differentiators. None of it depends on the vehicle's parameters,
// so a fleet search computes it once per pass and reuses it for every trial.
//
//   bounce: a measured -> v, x   (Eq. 11-12 / 18-19: integrate twice)
//   pitch:  theta' measured -> theta'' by inverting the velocity relation,
//           theta''[n+1] = (theta'[n+1] - theta'[n] - (1 - gamma) dt theta''[n]) / (gamma dt)
//           and theta by the displacement relation                       (Eq. 20-22)
#include <cmath>
#include <span>
#include <vector>

#include "roadfleet/vehicle/newmark.h"

namespace roadfleet {

/// Initial body state; the truth is unknown in service, and zero is the default.
/// Its errors show up as a constant and a linear trend in the profile (removed by
/// drift_removal.h); theta''[0] errors decay by -(1-gamma)/gamma per step.
struct BodyInitialState {
  double x_m = 0.0, v_mps = 0.0;
  double theta_rad = 0.0;
  /// NaN: estimated from the first two pitch-rate samples by a finite difference.
  double theta_acc_radps2 = NAN;
};

struct BodyKinematics {
  double dt_s = 0.0;
  std::vector<double> a_mps2, v_mps, x_m;                      ///< bounce at the CG
  std::vector<double> theta_rad, theta_rate_radps, theta_acc_radps2;  ///< pitch
};

/// Removes the polynomial drift of unknown integration constants and bias (see
/// InverseOptions::detrend_body_motion): x quadratic, v and theta linear.
void detrend_body_motion(BodyKinematics& body);

/// Bounce only (sprung mass: pitch_rate empty) or bounce and pitch (half-car).
/// The measured signals are taken by value and kept in the result (a_mps2,
/// theta_rate_radps): move them in to avoid a copy.
BodyKinematics integrate_body_kinematics(std::vector<double> accel_mps2, std::vector<double> pitch_rate_radps,
                                         double dt_s, NewmarkConstants newmark, const BodyInitialState& initial = {});

}  // namespace roadfleet
