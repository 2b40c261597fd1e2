#pragma once
// 4-DOF half-car (paper Fig. 1b, Eq. 3-9). Degrees of freedom, in this order,
//   x = [ys, theta, yu1, yu2]
// ys body bounce at the centre of gravity (up +), theta pitch (nose-up +, the front end
// rises), yu1 / yu2 front / rear axle displacement. The body attachment points move by
// ys + D1 theta (front, axle 1) and ys - D2 theta (rear, axle 2).
//     M x'' + C x' + K x = F(t),  F = [0, 0, Kt1 r1, Kt2 r2]          (Eq. 3)
// with M, C, K of Eq. 4-6 (see half_car_matrices) and r1, r2 the road under each axle.
#include <Eigen/Core>
#include <array>
#include <string_view>

namespace roadfleet {

struct HalfCarParameters {
  double ms_kg = 0.0;        ///< body (sprung) mass
  double Is_kgm2 = 0.0;      ///< body pitch moment of inertia
  double mu1_kg = 0.0;       ///< front axle (unsprung) mass
  double mu2_kg = 0.0;       ///< rear axle mass
  double Ks1_N_per_m = 0.0;  ///< front suspension stiffness
  double Ks2_N_per_m = 0.0;
  double Cs1_Ns_per_m = 0.0; ///< front suspension damping
  double Cs2_Ns_per_m = 0.0;
  double Kt1_N_per_m = 0.0;  ///< front tyre stiffness
  double Kt2_N_per_m = 0.0;
  double D1_m = 0.0;         ///< centre of gravity to front axle
  double D2_m = 0.0;         ///< centre of gravity to rear axle

  double wheelbase_m() const { return D1_m + D2_m; }
  friend bool operator==(const HalfCarParameters&, const HalfCarParameters&) = default;
};

inline constexpr std::size_t kHalfCarParameterCount = 12;
/// Field names as in the vehicle YAML (docs/formats.md), in the order of to_array().
inline constexpr std::array<std::string_view, kHalfCarParameterCount> kHalfCarParameterNames{
    "ms_kg", "Is_kgm2", "mu1_kg", "mu2_kg", "Ks1_N_per_m", "Ks2_N_per_m",
    "Cs1_Ns_per_m", "Cs2_Ns_per_m", "Kt1_N_per_m", "Kt2_N_per_m", "D1_m", "D2_m"};

std::array<double, kHalfCarParameterCount> to_array(const HalfCarParameters& p);
HalfCarParameters half_car_from_array(const std::array<double, kHalfCarParameterCount>& a);

/// Throws std::invalid_argument naming the field unless every value is finite, masses,
/// inertia, stiffnesses and lever arms are > 0 and dampings are >= 0.
void validate(const HalfCarParameters& p);

struct HalfCarMatrices {
  Eigen::Matrix4d M, C, K;
  /// Road input: F = B r with r = [r1, r2]; B = [0 0; 0 0; Kt1 0; 0 Kt2].
  Eigen::Matrix<double, 4, 2> B;
};

/// Mass, damping and stiffness matrices of Eq. 4-6 in the DOF order above.
HalfCarMatrices half_car_matrices(const HalfCarParameters& p);

}  // namespace roadfleet
