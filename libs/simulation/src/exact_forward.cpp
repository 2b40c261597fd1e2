#include "roadfleet/simulation/exact_forward.h"

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>
#include <stdexcept>

namespace roadfleet {
namespace {

// First-order-hold discretisation of z' = A z + G r (Franklin, Powell & Workman):
// exp([[A dt, G dt, 0], [0, 0, I], [0, 0, 0]]) = [[Phi, Gamma0, Gamma1], [0, I, I], [0, 0, I]].
struct Discretised {
  Eigen::MatrixXd Phi, Gamma0, Gamma1;
};

Discretised discretise_foh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G, double dt) {
  const Eigen::Index ns = A.rows(), ni = G.cols();
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(ns + 2 * ni, ns + 2 * ni);
  aug.topLeftCorner(ns, ns) = A * dt;
  aug.block(0, ns, ns, ni) = G * dt;
  aug.block(ns, ns + ni, ni, ni) = Eigen::MatrixXd::Identity(ni, ni);
  const Eigen::MatrixXd e = aug.exp();
  return {e.topLeftCorner(ns, ns), e.block(0, ns, ns, ni), e.block(0, ns + ni, ns, ni)};
}

}  // namespace

SprungMassResponse simulate_sprung_mass_exact(const SprungMassParameters& p, std::span<const double> road_m,
                                              double dt_s, double y0_m, double v0_mps) {
  validate(p);
  if (!(dt_s > 0)) throw std::invalid_argument("simulate_sprung_mass_exact: dt_s must be > 0");
  const std::size_t n = road_m.size();
  const double w2 = p.k_N_per_m / p.m_kg;
  Eigen::Matrix2d A;
  A << 0, 1, -w2, 0;
  const Discretised d = discretise_foh(A, Eigen::Vector2d(0, w2), dt_s);
  SprungMassResponse out{dt_s, std::vector<double>(n), std::vector<double>(n), std::vector<double>(n)};
  Eigen::Vector2d z(y0_m, v0_mps);
  for (std::size_t i = 0; i < n; ++i) {
    out.y_m[i] = z(0);
    out.v_mps[i] = z(1);
    out.a_mps2[i] = -w2 * (z(0) - road_m[i]);
    if (i + 1 < n) z = d.Phi * z + d.Gamma0.col(0) * road_m[i] + d.Gamma1.col(0) * (road_m[i + 1] - road_m[i]);
  }
  return out;
}

HalfCarResponse simulate_half_car_exact(const HalfCarParameters& p, std::span<const double> r1,
                                        std::span<const double> r2, double dt_s, const HalfCarState& initial) {
  validate(p);
  if (r1.size() != r2.size()) throw std::invalid_argument("simulate_half_car_exact: axle inputs differ in length");
  if (!(dt_s > 0)) throw std::invalid_argument("simulate_half_car_exact: dt_s must be > 0");
  const HalfCarMatrices m = half_car_matrices(p);
  const Eigen::Matrix4d Minv = m.M.inverse();
  Eigen::Matrix<double, 8, 8> A = Eigen::Matrix<double, 8, 8>::Zero();
  A.topRightCorner<4, 4>().setIdentity();
  A.bottomLeftCorner<4, 4>() = -Minv * m.K;
  A.bottomRightCorner<4, 4>() = -Minv * m.C;
  Eigen::Matrix<double, 8, 2> G = Eigen::Matrix<double, 8, 2>::Zero();
  G.bottomRows<4>() = Minv * m.B;
  const Discretised d = discretise_foh(A, G, dt_s);
  const Eigen::Matrix<double, 8, 8> Phi = d.Phi;
  const Eigen::Matrix<double, 8, 2> Gamma0 = d.Gamma0, Gamma1 = d.Gamma1;

  const std::size_t n = r1.size();
  HalfCarResponse out;
  out.dt_s = dt_s;
  for (int k = 0; k < 4; ++k) out.x[k].resize(n), out.v[k].resize(n), out.a[k].resize(n);
  Eigen::Matrix<double, 8, 1> z;
  for (int k = 0; k < 4; ++k) z(k) = initial.x[k], z(4 + k) = initial.v[k];
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d r(r1[i], r2[i]);
    const Eigen::Vector4d acc = Minv * (m.B * r - m.C * z.tail<4>() - m.K * z.head<4>());
    for (int k = 0; k < 4; ++k) out.x[k][i] = z(k), out.v[k][i] = z(4 + k), out.a[k][i] = acc(k);
    if (i + 1 < n) z = Phi * z + Gamma0 * r + Gamma1 * (Eigen::Vector2d(r1[i + 1], r2[i + 1]) - r);
  }
  return out;
}

}  // namespace roadfleet
