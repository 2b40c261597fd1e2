#pragma once
// Time histories produced by the forward models: every state, sampled at dt.
#include <array>
#include <vector>

namespace roadfleet {

/// Sprung mass: body displacement y, velocity and acceleration.
struct SprungMassResponse {
  double dt_s = 0.0;
  std::vector<double> y_m, v_mps, a_mps2;
};

/// Half-car, DOF order [ys, theta, yu1, yu2] (see half_car.h).
struct HalfCarResponse {
  double dt_s = 0.0;
  std::array<std::vector<double>, 4> x, v, a;

  /// What a body-mounted IMU measures: bounce acceleration and pitch rate.
  const std::vector<double>& body_accel_mps2() const { return a[0]; }
  const std::vector<double>& pitch_rate_radps() const { return v[1]; }
};

/// Initial state of the half-car (displacements and velocities of the four DOFs).
struct HalfCarState {
  std::array<double, 4> x{}, v{};
};

}  // namespace roadfleet
