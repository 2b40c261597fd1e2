#include "roadfleet/vehicle/half_car.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace roadfleet {

std::array<double, kHalfCarParameterCount> to_array(const HalfCarParameters& p) {
  return {p.ms_kg, p.Is_kgm2, p.mu1_kg, p.mu2_kg, p.Ks1_N_per_m, p.Ks2_N_per_m,
          p.Cs1_Ns_per_m, p.Cs2_Ns_per_m, p.Kt1_N_per_m, p.Kt2_N_per_m, p.D1_m, p.D2_m};
}

HalfCarParameters half_car_from_array(const std::array<double, kHalfCarParameterCount>& a) {
  return {a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8], a[9], a[10], a[11]};
}

void validate(const HalfCarParameters& p) {
  const auto a = to_array(p);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string name(kHalfCarParameterNames[i]);
    if (!std::isfinite(a[i])) throw std::invalid_argument(name + " must be finite");
    const bool damping = name.starts_with("Cs");
    if (damping ? a[i] < 0 : a[i] <= 0)
      throw std::invalid_argument(name + (damping ? " must be >= 0" : " must be > 0") + ", got " + std::to_string(a[i]));
  }
}

// Eq. 4-6: quadratic forms of the kinetic, dissipation and strain energies with the
// suspension elongations ys + D1 theta - yu1 and ys - D2 theta - yu2.
HalfCarMatrices half_car_matrices(const HalfCarParameters& p) {
  HalfCarMatrices m;
  m.M = Eigen::Vector4d(p.ms_kg, p.Is_kgm2, p.mu1_kg, p.mu2_kg).asDiagonal();
  const auto suspension = [&](double k1, double k2) {
    Eigen::Matrix4d S;
    S << k1 + k2, k1 * p.D1_m - k2 * p.D2_m, -k1, -k2,
         k1 * p.D1_m - k2 * p.D2_m, k1 * p.D1_m * p.D1_m + k2 * p.D2_m * p.D2_m, -k1 * p.D1_m, k2 * p.D2_m,
         -k1, -k1 * p.D1_m, k1, 0,
         -k2, k2 * p.D2_m, 0, k2;
    return S;
  };
  m.C = suspension(p.Cs1_Ns_per_m, p.Cs2_Ns_per_m);
  m.K = suspension(p.Ks1_N_per_m, p.Ks2_N_per_m);
  m.K(2, 2) += p.Kt1_N_per_m;
  m.K(3, 3) += p.Kt2_N_per_m;
  m.B.setZero();
  m.B(2, 0) = p.Kt1_N_per_m;
  m.B(3, 1) = p.Kt2_N_per_m;
  return m;
}

}  // namespace roadfleet
