#include "roadfleet/inverse/invert_half_car.h"

#include <stdexcept>

#include "roadfleet/inverse/band_limit.h"

namespace roadfleet {

AxleInverseCoefficients front_axle_coefficients(const HalfCarParameters& p) {
  const double L = p.wheelbase_m();
  return {p.D1_m, -p.Is_kgm2 / L, -p.D2_m * p.ms_kg / L, p.Ks1_N_per_m, p.Cs1_Ns_per_m, p.mu1_kg, p.Kt1_N_per_m};
}

AxleInverseCoefficients rear_axle_coefficients(const HalfCarParameters& p) {
  const double L = p.wheelbase_m();
  return {-p.D2_m, p.Is_kgm2 / L, -p.D1_m * p.ms_kg / L, p.Ks2_N_per_m, p.Cs2_Ns_per_m, p.mu2_kg, p.Kt2_N_per_m};
}

void axle_profile(const BodyKinematics& body, const AxleInverseCoefficients& c, NewmarkConstants nm,
                  std::span<double> out, const AxleInitialState* initial) {
  const std::size_t n = body.x_m.size();
  if (out.size() != n || body.theta_rad.size() != n)
    throw std::invalid_argument("axle_profile: needs half-car kinematics and an output of the same length");
  if (n == 0) return;
  const double dt = body.dt_s;
  const double* a = body.a_mps2.data();
  const double* vb = body.v_mps.data();
  const double* xb = body.x_m.data();
  const double* th = body.theta_rad.data();
  const double* thd = body.theta_rate_radps.data();
  const double* thdd = body.theta_acc_radps2.data();
  const double d = c.lever_m, ks = c.Ks_N_per_m, cs = c.Cs_Ns_per_m;
  const double inv_kt = 1.0 / c.Kt_N_per_m;
  const double c_v0 = dt * (1.0 - nm.gamma), c_v1 = dt * nm.gamma;
  const double c_x0 = dt * dt * (0.5 - nm.beta), c_x1 = dt * dt * nm.beta;
  const double inv_eff = 1.0 / (ks * c_x1 + cs * c_v1);  // Eq. 27: yu'' coefficient of the suspension law

  double y, v, acc;
  double force = c.force_per_pitch_acc * thdd[0] + c.force_per_bounce_acc * a[0];  // Eq. 23-24
  if (initial) {
    y = initial->y_m, v = initial->v_mps, acc = initial->a_mps2;
  } else {
    v = vb[0] + d * thd[0];
    y = xb[0] + d * th[0] - force / ks;
    acc = a[0] + d * thdd[0];
  }
  out[0] = y + (c.mu_kg * acc - force) * inv_kt;  // Eq. 30-31
  for (std::size_t i = 1; i < n; ++i) {
    force = c.force_per_pitch_acc * thdd[i] + c.force_per_bounce_acc * a[i];
    const double y_pred = y + dt * v + c_x0 * acc;
    const double v_pred = v + c_v0 * acc;
    const double g = ks * (xb[i] + d * th[i]) + cs * (vb[i] + d * thd[i]) - force;  // Eq. 25-26
    acc = (g - ks * y_pred - cs * v_pred) * inv_eff;                                 // Eq. 27
    y = y_pred + c_x1 * acc;                                                          // Eq. 28
    v = v_pred + c_v1 * acc;                                                          // Eq. 29
    out[i] = y + (c.mu_kg * acc - force) * inv_kt;                                    // Eq. 30-31
  }
}

AxleProfiles invert_half_car(const HalfCarParameters& p, std::span<const double> accel,
                             std::span<const double> pitch_rate, double dt_s, const InverseOptions& options,
                             const HalfCarInitialState* initial) {
  validate(p);
  if (accel.size() != pitch_rate.size())
    throw std::invalid_argument("invert_half_car: acceleration and pitch rate differ in length");
  BodyKinematics body = integrate_body_kinematics(
      band_limit(accel, dt_s, options.band_limit_cutoff_hz, options.band_limit_order),
      band_limit(pitch_rate, dt_s, options.band_limit_cutoff_hz, options.band_limit_order), dt_s, options.newmark,
      initial ? initial->body : BodyInitialState{});
  if (options.detrend_body_motion) detrend_body_motion(body);
  AxleProfiles out{std::vector<double>(accel.size()), std::vector<double>(accel.size())};
  axle_profile(body, front_axle_coefficients(p), options.newmark, out.axle1_m, initial ? &initial->axle1 : nullptr);
  axle_profile(body, rear_axle_coefficients(p), options.newmark, out.axle2_m, initial ? &initial->axle2 : nullptr);
  mark_settling(options, dt_s, out.axle1_m);
  mark_settling(options, dt_s, out.axle2_m);
  return out;
}

}  // namespace roadfleet
