#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "roadfleet/signal/random_walk_smoother.h"
#include "roadfleet/signal/statistics.h"

namespace roadfleet {
namespace {

// The same estimate by the batch least squares it minimises (header), solved densely.
std::vector<double> batch_least_squares(const std::vector<double>& y, const std::vector<double>& q, double r) {
  const auto n = static_cast<Eigen::Index>(y.size());
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(n, n) / r;
  Eigen::VectorXd b = Eigen::Map<const Eigen::VectorXd>(y.data(), n) / r;
  for (Eigen::Index k = 1; k < n; ++k) {
    const double w = 1.0 / q[static_cast<std::size_t>(k)];
    a(k, k) += w, a(k - 1, k - 1) += w, a(k, k - 1) -= w, a(k - 1, k) -= w;
  }
  const Eigen::VectorXd x = a.ldlt().solve(b);
  return {x.data(), x.data() + n};
}

TEST(RandomWalkSmoother, EqualsTheBatchLeastSquares) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.001, 0.05);
  std::vector<double> y(60), q(60);
  for (std::size_t k = 0; k < y.size(); ++k) y[k] = 3.0 * g(rng), q[k] = u(rng);
  const auto x = smooth_random_walk(y, q, 9.0);
  const auto ref = batch_least_squares(y, q, 9.0);
  for (std::size_t k = 0; k < y.size(); ++k) EXPECT_NEAR(x[k], ref[k], 1e-10) << k;
}

TEST(RandomWalkSmoother, LimitsAreTheMeanAndTheMeasurements) {
  const std::vector<double> y{1.0, -2.0, 4.0, 0.5};
  const auto still = smooth_random_walk(y, std::vector<double>(4, 0.0), 2.0);
  for (double v : still) EXPECT_NEAR(v, mean(y), 1e-12);
  const auto exact = smooth_random_walk(y, std::vector<double>(4, 1.0), 0.0);
  for (std::size_t k = 0; k < y.size(); ++k) EXPECT_NEAR(exact[k], y[k], 1e-12);
  EXPECT_THROW(smooth_random_walk({}, {}, 1.0), std::invalid_argument);
  EXPECT_THROW(smooth_random_walk(y, std::vector<double>(3, 0.0), 1.0), std::invalid_argument);
}

TEST(RandomWalkSmoother, BeatsAConstantOffsetOnAWanderingOne) {
  // The map-matching case: 0.07 m random-walk steps (0.1 m/s speed error at 1 Hz), 50
  // fixes of 1 m GNSS error. (With 3 m the smoother's memory, sqrt(r / q) = 42 fixes,
  // spans the run and it is nearly the constant: 1 % better.) Measured: 0.215 vs 0.251 m.
  std::mt19937_64 rng(2026);
  std::normal_distribution<double> g(0.0, 1.0);
  const std::size_t n = 50, trials = 400;
  const double r = 1.0, q = 0.005;
  double sq_smooth = 0, sq_const = 0;
  for (std::size_t t = 0; t < trials; ++t) {
    std::vector<double> x(n), y(n);
    for (std::size_t k = 0; k < n; ++k) {
      x[k] = (k ? x[k - 1] : 0.0) + std::sqrt(q) * g(rng);
      y[k] = x[k] + std::sqrt(r) * g(rng);
    }
    const auto xs = smooth_random_walk(y, std::vector<double>(n, q), r);
    const double c = mean(y);
    for (std::size_t k = 0; k < n; ++k) sq_smooth += (xs[k] - x[k]) * (xs[k] - x[k]), sq_const += (c - x[k]) * (c - x[k]);
  }
  const double rms_smooth = std::sqrt(sq_smooth / (n * trials)), rms_const = std::sqrt(sq_const / (n * trials));
  std::printf("  RMS error: smoother %.3f m, constant offset %.3f m\n", rms_smooth, rms_const);
  EXPECT_LT(rms_smooth, 0.9 * rms_const);
}

}  // namespace
}  // namespace roadfleet
