#pragma once
// Newmark-beta time integration constants (paper Eq. 10). Over a step dt,
//   v[n+1] = v[n] + dt ((1 - gamma) a[n] + gamma a[n+1])
//   x[n+1] = x[n] + dt v[n] + dt^2 ((0.5 - beta) a[n] + beta a[n+1])
// The paper takes gamma = 0.8 and beta = 0.25 (0.5 + gamma)^2 = 0.4225: unconditionally
// stable with numerical damping of the highest frequencies, which also makes the
// inverse's differentiation (a[n+1] from v[n+1]) forget its unknown start, since the
// error is multiplied by -(1 - gamma) / gamma = -0.25 every step.
namespace roadfleet {

struct NewmarkConstants {
  double gamma = 0.8;
  double beta = 0.4225;

  /// beta = 0.25 (0.5 + gamma)^2, the paper's choice for a given gamma (Eq. 10).
  static NewmarkConstants with_gamma(double gamma) { return {gamma, 0.25 * (0.5 + gamma) * (0.5 + gamma)}; }
};

}  // namespace roadfleet
