#include <gtest/gtest.h>

#include <cmath>

#include "roadfleet/optim/nelder_mead.h"

namespace roadfleet {
namespace {

double rosenbrock(const Eigen::VectorXd& x) {
  double s = 0;
  for (Eigen::Index i = 0; i + 1 < x.size(); ++i)
    s += 100 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1 - x[i], 2);
  return s;
}

TEST(NelderMead, Rosenbrock2DFromClassicStart) {
  const auto r = nelder_mead_minimize(rosenbrock, Eigen::Vector2d(-1.2, 1.0));
  std::printf("NM Rosenbrock 2-D: %d evaluations, %d iterations, %d restarts, f=%.3g\n", r.evaluations,
              r.iterations, r.restarts, r.f);
  EXPECT_EQ(r.stop_reason, NelderMeadStop::Converged);
  EXPECT_NEAR(r.x[0], 1.0, 1e-7);
  EXPECT_NEAR(r.x[1], 1.0, 1e-7);
  EXPECT_LT(r.f, 1e-14);
  EXPECT_LT(r.evaluations, 1000);
}

TEST(NelderMead, Rosenbrock4D) {
  const auto r = nelder_mead_minimize(rosenbrock, Eigen::Vector4d(-1.0, 0.5, -0.5, 2.0));
  std::printf("NM Rosenbrock 4-D: %d evaluations, %d restarts, f=%.3g\n", r.evaluations, r.restarts, r.f);
  EXPECT_EQ(r.stop_reason, NelderMeadStop::Converged);
  EXPECT_LT((r.x.array() - 1).abs().maxCoeff(), 1e-6) << r.x.transpose();
}

TEST(NelderMead, BoundsClampAndActiveBound) {
  // Unconstrained optimum (1, 1) is outside x0 <= 0.5: the answer is on the bound,
  // x1 = x0^2 = 0.25, and no evaluated point leaves the box.
  NelderMeadOptions o;
  o.lower = Eigen::Vector2d(-2, -2);
  o.upper = Eigen::Vector2d(0.5, 2);
  int outside = 0;
  const auto r = nelder_mead_minimize(
      [&](const Eigen::VectorXd& x) {
        outside += (x.array() < o.lower.array()).any() || (x.array() > o.upper.array()).any();
        return rosenbrock(x);
      },
      Eigen::Vector2d(3.0, 0.0), o);  // x0 outside: clamped first
  EXPECT_EQ(outside, 0);
  EXPECT_NEAR(r.x[0], 0.5, 1e-7);
  EXPECT_NEAR(r.x[1], 0.25, 1e-6);
}

TEST(NelderMead, MaxEvaluationsHonoured) {
  NelderMeadOptions o;
  o.max_evaluations = 50;
  int calls = 0;
  const auto r = nelder_mead_minimize(
      [&](const Eigen::VectorXd& x) {
        ++calls;
        return rosenbrock(x);
      },
      Eigen::Vector2d(-1.2, 1.0), o);
  EXPECT_EQ(r.stop_reason, NelderMeadStop::MaxEvaluations);
  EXPECT_EQ(calls, 50);
  EXPECT_EQ(r.evaluations, 50);
  EXPECT_DOUBLE_EQ(r.f, rosenbrock(r.x));
}

TEST(NelderMead, ScaledProblemUsesRelativeSteps) {
  // Parameters of very different magnitude (like a mass in kg and a stiffness in N/m).
  const Eigen::Vector2d truth(14000, 3.5e6);
  const auto f = [&](const Eigen::VectorXd& x) {
    return std::pow(x[0] / truth[0] - 1, 2) + 10 * std::pow(x[1] / truth[1] - 1, 2);
  };
  const auto r = nelder_mead_minimize(f, Eigen::Vector2d(12000, 3.9e6));
  EXPECT_NEAR(r.x[0] / truth[0], 1.0, 1e-8);
  EXPECT_NEAR(r.x[1] / truth[1], 1.0, 1e-8);
}

TEST(NelderMead, Validation) {
  NelderMeadOptions o;
  o.initial_step = Eigen::Vector2d(1, 0);
  EXPECT_THROW(nelder_mead_minimize(rosenbrock, Eigen::Vector2d(0, 0), o), std::invalid_argument);
  o = {};
  o.lower = Eigen::Vector3d::Zero();
  EXPECT_THROW(nelder_mead_minimize(rosenbrock, Eigen::Vector2d(0, 0), o), std::invalid_argument);
}

}  // namespace
}  // namespace roadfleet
