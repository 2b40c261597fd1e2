#include "roadfleet/simulation/newmark_forward.h"

#include <Eigen/Dense>
#include <stdexcept>

namespace roadfleet {
namespace {

void check_inputs(std::size_t n1, std::size_t n2, double dt_s) {
  if (n1 != n2) throw std::invalid_argument("forward model: axle road inputs differ in length");
  if (!(dt_s > 0)) throw std::invalid_argument("forward model: dt_s must be > 0");
}

}  // namespace

SprungMassResponse simulate_sprung_mass_newmark(const SprungMassParameters& p, std::span<const double> road_m,
                                                double dt_s, NewmarkConstants nm, double y0_m, double v0_mps) {
  validate(p);
  check_inputs(road_m.size(), road_m.size(), dt_s);
  const std::size_t n = road_m.size();
  SprungMassResponse out{dt_s, std::vector<double>(n), std::vector<double>(n), std::vector<double>(n)};
  if (n == 0) return out;
  const double w2 = p.k_N_per_m / p.m_kg;
  double y = y0_m, v = v0_mps, a = -w2 * (y - road_m[0]);  // Eq. 1 at t = 0
  const double meff = 1.0 + nm.beta * dt_s * dt_s * w2;
  for (std::size_t i = 0;; ++i) {
    out.y_m[i] = y;
    out.v_mps[i] = v;
    out.a_mps2[i] = a;
    if (i + 1 == n) break;
    const double y_pred = y + dt_s * v + dt_s * dt_s * (0.5 - nm.beta) * a;
    const double v_pred = v + dt_s * (1.0 - nm.gamma) * a;
    a = -w2 * (y_pred - road_m[i + 1]) / meff;
    y = y_pred + nm.beta * dt_s * dt_s * a;
    v = v_pred + nm.gamma * dt_s * a;
  }
  return out;
}

HalfCarResponse simulate_half_car_newmark(const HalfCarParameters& p, std::span<const double> r1,
                                          std::span<const double> r2, double dt_s, NewmarkConstants nm,
                                          const HalfCarState& initial) {
  validate(p);
  check_inputs(r1.size(), r2.size(), dt_s);
  const std::size_t n = r1.size();
  HalfCarResponse out;
  out.dt_s = dt_s;
  for (int d = 0; d < 4; ++d) out.x[d].resize(n), out.v[d].resize(n), out.a[d].resize(n);
  if (n == 0) return out;
  const HalfCarMatrices m = half_car_matrices(p);
  const Eigen::PartialPivLU<Eigen::Matrix4d> effective(m.M + nm.gamma * dt_s * m.C + nm.beta * dt_s * dt_s * m.K);
  Eigen::Vector4d x = Eigen::Map<const Eigen::Vector4d>(initial.x.data());
  Eigen::Vector4d v = Eigen::Map<const Eigen::Vector4d>(initial.v.data());
  Eigen::Vector4d a = m.M.diagonal().cwiseInverse().asDiagonal() * (m.B * Eigen::Vector2d(r1[0], r2[0]) - m.C * v - m.K * x);
  for (std::size_t i = 0;; ++i) {
    for (int d = 0; d < 4; ++d) out.x[d][i] = x(d), out.v[d][i] = v(d), out.a[d][i] = a(d);
    if (i + 1 == n) break;
    const Eigen::Vector4d x_pred = x + dt_s * v + dt_s * dt_s * (0.5 - nm.beta) * a;
    const Eigen::Vector4d v_pred = v + dt_s * (1.0 - nm.gamma) * a;
    a = effective.solve(m.B * Eigen::Vector2d(r1[i + 1], r2[i + 1]) - m.C * v_pred - m.K * x_pred);
    x = x_pred + nm.beta * dt_s * dt_s * a;
    v = v_pred + nm.gamma * dt_s * a;
  }
  return out;
}

HalfCarState half_car_static_state(const HalfCarParameters& p, double r1_m, double r2_m) {
  const HalfCarMatrices m = half_car_matrices(p);
  const Eigen::Vector4d x = m.K.ldlt().solve(m.B * Eigen::Vector2d(r1_m, r2_m));
  HalfCarState s;
  for (int d = 0; d < 4; ++d) s.x[d] = x(d);
  return s;
}

}  // namespace roadfleet
