#include "roadfleet/inverse/body_kinematics.h"

#include <cmath>
#include <stdexcept>

#include "roadfleet/signal/detrend.h"

namespace roadfleet {

void detrend_body_motion(BodyKinematics& body) {
  detrend_polynomial_in_place(body.x_m, 2);
  detrend_polynomial_in_place(body.v_mps, 1);
  detrend_polynomial_in_place(body.theta_rad, 1);
}

BodyKinematics integrate_body_kinematics(std::vector<double> accel, std::vector<double> pitch_rate, double dt,
                                         NewmarkConstants nm, const BodyInitialState& init) {
  if (!(dt > 0)) throw std::invalid_argument("integrate_body_kinematics: dt_s must be > 0");
  if (!pitch_rate.empty() && pitch_rate.size() != accel.size())
    throw std::invalid_argument("integrate_body_kinematics: pitch rate and acceleration differ in length");
  const std::size_t n = accel.size();
  BodyKinematics k;
  k.dt_s = dt;
  k.a_mps2 = std::move(accel);
  k.theta_rate_radps = std::move(pitch_rate);
  k.v_mps.resize(n);
  k.x_m.resize(n);
  const std::vector<double>& a = k.a_mps2;
  const std::vector<double>& w = k.theta_rate_radps;
  const double c_v0 = dt * (1.0 - nm.gamma), c_v1 = dt * nm.gamma;
  const double c_x0 = dt * dt * (0.5 - nm.beta), c_x1 = dt * dt * nm.beta;
  // Eq. 11-12 (18-19): Newmark integration of the measured bounce acceleration.
  double x = init.x_m, v = init.v_mps;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) {
      x += dt * v + c_x0 * a[i - 1] + c_x1 * a[i];
      v += c_v0 * a[i - 1] + c_v1 * a[i];
    }
    k.x_m[i] = x;
    k.v_mps[i] = v;
  }
  if (w.empty()) return k;
  k.theta_acc_radps2.resize(n);
  k.theta_rad.resize(n);
  // Eq. 20-22: the velocity relation solved for the new acceleration differentiates
  // the measured rate; the displacement relation then integrates it.
  double th = init.theta_rad, acc = init.theta_acc_radps2;
  if (std::isnan(acc)) acc = n > 1 ? (w[1] - w[0]) / dt : 0.0;
  const double inv_c_v1 = 1.0 / c_v1;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) {
      const double acc_new = (w[i] - w[i - 1] - c_v0 * acc) * inv_c_v1;
      th += dt * w[i - 1] + c_x0 * acc + c_x1 * acc_new;
      acc = acc_new;
    }
    k.theta_rad[i] = th;
    k.theta_acc_radps2[i] = acc;
  }
  return k;
}

}  // namespace roadfleet
