#include "roadfleet/vehicle/plausible_half_car.h"

#include <cmath>
#include <numbers>

namespace roadfleet {
namespace {

constexpr double kGravity_mps2 = 9.81;

double excess(double value, const PlausibleRange& r) {
  if (value > r.max) return std::log(value / r.max);
  if (value < r.min) return std::log(value / r.min);
  return 0.0;
}

}  // namespace

std::array<double, kPlausibilityFigures> plausibility_excess(const HalfCarParameters& p,
                                                             const PlausibleHalfCarRanges& r) {
  const double L = p.wheelbase_m();
  const double two_pi = 2.0 * std::numbers::pi;
  std::array<double, kPlausibilityFigures> out{};
  const struct {
    double m, ks, cs, kt, mu;
  } axles[2] = {{p.ms_kg * p.D2_m / L, p.Ks1_N_per_m, p.Cs1_Ns_per_m, p.Kt1_N_per_m, p.mu1_kg},
                {p.ms_kg * p.D1_m / L, p.Ks2_N_per_m, p.Cs2_Ns_per_m, p.Kt2_N_per_m, p.mu2_kg}};
  for (int a = 0; a < 2; ++a) {
    const auto& x = axles[a];
    double* o = out.data() + 5 * a;
    o[0] = excess(std::sqrt(x.ks / x.m) / two_pi, r.suspension_frequency_hz);
    o[1] = excess(std::sqrt((x.ks + x.kt) / x.mu) / two_pi, r.wheel_hop_frequency_hz);
    o[2] = excess(x.cs / (2.0 * std::sqrt(x.ks * x.m)), r.damping_ratio);
    o[3] = excess(kGravity_mps2 * (x.m + x.mu) / x.kt, r.static_tyre_deflection_m);
    o[4] = excess(x.mu / x.m, r.unsprung_mass_ratio);
  }
  out[10] = excess(p.Is_kgm2 / (p.ms_kg * p.D1_m * p.D2_m), r.pitch_dynamic_index);
  return out;
}

}  // namespace roadfleet
