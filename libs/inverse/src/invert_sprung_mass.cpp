#include "roadfleet/inverse/invert_sprung_mass.h"

#include <stdexcept>

#include "roadfleet/inverse/band_limit.h"

namespace roadfleet {

void sprung_mass_profile(const BodyKinematics& body, double m_over_k_s2, std::span<double> out_m) {
  if (out_m.size() != body.x_m.size()) throw std::invalid_argument("sprung_mass_profile: output size mismatch");
  for (std::size_t i = 0; i < out_m.size(); ++i) out_m[i] = body.x_m[i] + m_over_k_s2 * body.a_mps2[i];  // Eq. 16
}

std::vector<double> invert_sprung_mass(const SprungMassParameters& p, std::span<const double> accel, double dt_s,
                                       const InverseOptions& options, const BodyInitialState& initial) {
  validate(p);
  BodyKinematics body = integrate_body_kinematics(
      band_limit(accel, dt_s, options.band_limit_cutoff_hz, options.band_limit_order), {}, dt_s, options.newmark,
      initial);
  if (options.detrend_body_motion) detrend_body_motion(body);
  std::vector<double> r(accel.size());
  sprung_mass_profile(body, p.m_over_k_s2(), r);
  mark_settling(options, dt_s, r);
  return r;
}

}  // namespace roadfleet
