#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "roadfleet/vehicle/reference_vehicles.h"
#include "roadfleet/signal/statistics.h"
#include "roadfleet/simulation/axle_road.h"
#include "roadfleet/simulation/exact_forward.h"
#include "roadfleet/simulation/measurement_noise.h"
#include "roadfleet/simulation/newmark_forward.h"

namespace roadfleet {
namespace {

constexpr HalfCarParameters kTable1 = kTable1HalfCar;

AxleRoadInputs sine_road(std::size_t n, double dt, double speed, double wavelength) {
  std::vector<double> c = chainage_from_speed(std::vector<double>(n, speed), dt, 10.0);
  return road_under_axles([&](double x) { return 0.01 * std::sin(2 * std::numbers::pi * x / wavelength); }, c,
                          kTable1.wheelbase_m());
}

std::vector<double> diff(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  return d;
}

TEST(Forward, NewmarkTrapezoidConvergesToExact) {
  // Trapezoidal Newmark (gamma 0.5, beta 0.25) is second order: halving dt quarters the error.
  double errors[2];
  for (int k = 0; k < 2; ++k) {
    const double dt = 0.002 / (1 << k);
    const std::size_t n = static_cast<std::size_t>(4.0 / dt);
    const auto in = sine_road(n, dt, 20.0, 8.0);
    const auto nm = simulate_half_car_newmark(kTable1, in.axle1_m, in.axle2_m, dt, {0.5, 0.25});
    const auto ex = simulate_half_car_exact(kTable1, in.axle1_m, in.axle2_m, dt);
    errors[k] = rms(diff(nm.body_accel_mps2(), ex.body_accel_mps2())) / rms(ex.body_accel_mps2());
  }
  EXPECT_LT(errors[0], 0.02);
  EXPECT_NEAR(errors[0] / errors[1], 4.0, 0.5);
}

TEST(Forward, PaperNewmarkCloseToExactAtOneKilohertz) {
  const double dt = 0.001;
  const auto in = sine_road(5000, dt, 20.0, 5.0);
  const auto nm = simulate_half_car_newmark(kTable1, in.axle1_m, in.axle2_m, dt, NewmarkConstants{});
  const auto ex = simulate_half_car_exact(kTable1, in.axle1_m, in.axle2_m, dt);
  const double err = rms(diff(nm.pitch_rate_radps(), ex.pitch_rate_radps())) / rms(ex.pitch_rate_radps());
  EXPECT_LT(err, 0.05) << "gamma 0.8 numerical damping";
  EXPECT_GT(err, 1e-4) << "the two models must be genuinely different";
}

TEST(Forward, SprungMassExactMatchesAnalyticResonance) {
  // Free vibration from y0 = 1 mm: y = y0 cos(w t) exactly.
  const SprungMassParameters p{15000, 3.5e6};
  const double dt = 0.001, w = std::sqrt(p.k_N_per_m / p.m_kg);
  const auto ex = simulate_sprung_mass_exact(p, std::vector<double>(3000, 0.0), dt, 1e-3);
  double worst = 0;
  for (std::size_t i = 0; i < ex.y_m.size(); ++i)
    worst = std::max(worst, std::abs(ex.y_m[i] - 1e-3 * std::cos(w * dt * static_cast<double>(i))));
  EXPECT_LT(worst, 1e-12);
}

TEST(Forward, StaticStateStaysAtRest) {
  const auto s = half_car_static_state(kTable1, 0.02, -0.01);
  const std::vector<double> r1(500, 0.02), r2(500, -0.01);
  const auto nm = simulate_half_car_newmark(kTable1, r1, r2, 0.001, NewmarkConstants{}, s);
  EXPECT_LT(rms(nm.body_accel_mps2()), 1e-12);
  EXPECT_NEAR(nm.x[2].back(), s.x[2], 1e-12);
}

TEST(Noise, PowerRatioAsDefined) {
  std::mt19937_64 rng(7);
  std::vector<double> a(200000);
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = std::sin(0.01 * static_cast<double>(i));
  const auto noisy = add_measurement_noise(a, 100.0, rng);
  const double snr = variance(a) / variance(diff(noisy, a));
  EXPECT_NEAR(snr, 100.0, 2.0);
  EXPECT_EQ(add_measurement_noise(a, INFINITY, rng), a);
}

}  // namespace
}  // namespace roadfleet
