#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "roadfleet/optim/cross_entropy.h"
#include "roadfleet/optim/nelder_mead.h"

namespace roadfleet {
namespace {

double sphere(const Eigen::VectorXd& x) { return x.squaredNorm(); }

double rosenbrock(const Eigen::VectorXd& x) {
  double s = 0;
  for (Eigen::Index i = 0; i + 1 < x.size(); ++i)
    s += 100 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1 - x[i], 2);
  return s;
}

double rastrigin(const Eigen::VectorXd& x) {
  double s = 10.0 * static_cast<double>(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) s += x[i] * x[i] - 10 * std::cos(2 * std::numbers::pi * x[i]);
  return s;
}

CrossEntropyOptions options(int dim, double mean, double std) {
  CrossEntropyOptions o;
  o.initial_mean = Eigen::VectorXd::Constant(dim, mean);
  o.initial_std = Eigen::VectorXd::Constant(dim, std);
  return o;
}

TEST(CrossEntropy, Sphere10D) {
  auto o = options(10, 5.0, 10.0);
  o.std_tolerance = 1e-9;
  const auto r = cross_entropy_minimize(sphere, o);
  EXPECT_EQ(r.stop_reason, CrossEntropyStop::StdConverged) << to_string(r.stop_reason);
  EXPECT_LT(r.best_point.cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT(r.best_objective, 1e-14);
  EXPECT_EQ(r.evaluations, static_cast<long long>(r.generations) * o.population);
  EXPECT_EQ(r.best_history.size(), static_cast<std::size_t>(r.generations));
  EXPECT_TRUE(std::is_sorted(r.best_history.rbegin(), r.best_history.rend()));  // non-increasing
  EXPECT_DOUBLE_EQ(r.best_history.back(), r.best_objective);
  EXPECT_DOUBLE_EQ(sphere(r.best_point), r.best_objective);
}

TEST(CrossEntropy, ShiftedIllConditionedEllipsoid10D) {
  // f = sum_i 10^(6 i / 9) (x_i - c_i)^2: condition number 1e6, optimum off the origin.
  Eigen::VectorXd c(10), w(10);
  for (int i = 0; i < 10; ++i) c[i] = 3.0 - 0.7 * i, w[i] = std::pow(10.0, 6.0 * i / 9.0);
  const BatchObjective f = [&](const Eigen::MatrixXd& x, Eigen::VectorXd& out) {
    out = w.transpose() * (x.colwise() - c).array().square().matrix();
  };
  auto o = options(10, 0.0, 5.0);
  o.std_tolerance = 1e-10;
  const auto r = cross_entropy_minimize(f, o);
  EXPECT_EQ(r.stop_reason, CrossEntropyStop::StdConverged) << to_string(r.stop_reason);
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(r.best_point[i], c[i], 1e-6 / std::sqrt(w[i])) << i;
  EXPECT_LT(r.best_objective, 1e-12);
}

TEST(CrossEntropy, Rosenbrock2DAnd4DThenNelderMead) {
  // Independent normals creep along Rosenbrock's curved valley and the std converges
  // before the end of it; injections restart the creep from the best point. A local
  // Nelder-Mead refine from the CE answer then closes the gap (the intended use).
  for (int dim : {2, 4}) {
    SCOPED_TRACE(dim);
    auto o = options(dim, -1.0, 2.0);
    o.std_tolerance = 1e-8;
    o.max_generations = 5000;
    o.stall_generations = 0;
    const auto plain = cross_entropy_minimize(rosenbrock, o);
    o.max_injections = 20;
    const auto r = cross_entropy_minimize(rosenbrock, o);
    const double err = (r.best_point.array() - 1).abs().maxCoeff();
    const auto nm = nelder_mead_minimize(rosenbrock, r.best_point);
    std::printf("Rosenbrock %d-D: CE f %.3g (no injection %.3g), |x-1|max %.2e, %d gens, %lld evals, %d injections;"
                " NM %d evals -> |x-1|max %.2e\n",
                dim, r.best_objective, plain.best_objective, err, r.generations, r.evaluations, r.injections_used,
                nm.evaluations, (nm.x.array() - 1).abs().maxCoeff());
    EXPECT_EQ(r.injections_used, 20);
    EXPECT_LT(r.best_objective, 0.1 * plain.best_objective);
    if (dim == 2) {
      EXPECT_LT(err, 1e-3) << r.best_point.transpose();
    } else {
      EXPECT_LT(r.best_objective, 0.2);  // in the valley, not at the 4-D local minimum near x0 = -0.78
    }
    EXPECT_EQ(nm.stop_reason, NelderMeadStop::Converged);
    EXPECT_LT((nm.x.array() - 1).abs().maxCoeff(), 1e-7) << nm.x.transpose();
    EXPECT_LE(nm.f, r.best_objective);
  }
}

TEST(CrossEntropy, InjectionHelpsOnRastrigin2D) {
  // Small population, start far from the global minimum at 0: plain CE often settles in
  // a local minimum (f ~ 1, 2, ...); injections restart the search around the best point.
  const int seeds = 40;
  int ok_plain = 0, ok_inject = 0;
  double sum_plain = 0, sum_inject = 0;
  for (int s = 1; s <= seeds; ++s) {
    auto o = options(2, 3.0, 1.5);
    o.population = 40;
    o.lower = Eigen::VectorXd::Constant(2, -5.12);
    o.upper = Eigen::VectorXd::Constant(2, 5.12);
    o.std_tolerance = 1e-4;
    o.seed = static_cast<std::uint64_t>(s);
    o.max_injections = 0;
    const auto plain = cross_entropy_minimize(rastrigin, o);
    o.max_injections = 8;
    const auto inj = cross_entropy_minimize(rastrigin, o);
    EXPECT_LE(inj.injections_used, 8);
    EXPECT_LE(inj.best_objective, plain.best_objective);  // same stream up to the first injection
    ok_plain += plain.best_objective < 1e-6;
    ok_inject += inj.best_objective < 1e-6;
    sum_plain += plain.best_objective;
    sum_inject += inj.best_objective;
  }
  std::printf("Rastrigin 2-D, %d seeds: success plain %d, with injections %d; mean best %.4f vs %.4f\n", seeds,
              ok_plain, ok_inject, sum_plain / seeds, sum_inject / seeds);
  EXPECT_GE(ok_inject, ok_plain + seeds / 4);
  EXPECT_LT(sum_inject, 0.5 * sum_plain);
}

TEST(CrossEntropy, InjectionScheduleFollowsFormula) {
  // Every generation with a constant cost converges immediately if std_tolerance is huge:
  // each generation then injects, and the progress shows sigma = initial_std / max(1, j-1).
  auto o = options(3, 0.0, 2.0);
  o.std_tolerance = 1e9;
  o.max_injections = 5;
  std::vector<double> injected_std;
  const auto r = cross_entropy_minimize(
      [](const Eigen::VectorXd&) { return 1.0; }, o, [&](const CrossEntropyProgress& p) {
        if (p.injected) injected_std.push_back(p.std[0]);
        return true;
      });
  EXPECT_EQ(r.injections_used, 5);
  EXPECT_EQ(r.generations, 6);
  EXPECT_EQ(r.stop_reason, CrossEntropyStop::StdConverged);
  ASSERT_EQ(injected_std.size(), 5u);
  EXPECT_DOUBLE_EQ(injected_std[0], 2.0);
  EXPECT_DOUBLE_EQ(injected_std[1], 2.0);
  EXPECT_DOUBLE_EQ(injected_std[2], 1.0);
  EXPECT_DOUBLE_EQ(injected_std[3], 2.0 / 3);
  EXPECT_DOUBLE_EQ(injected_std[4], 0.5);
}

TEST(CrossEntropy, BoundsAlwaysRespected) {
  // Optimum outside the box, wide initial std: the answer sits on the bound, and no
  // trial ever leaves [lower, upper].
  auto o = options(3, 0.5, 50.0);
  o.lower = Eigen::Vector3d(0.0, -1.0, 0.4);
  o.upper = Eigen::Vector3d(1.0, 2.0, 0.6);
  o.max_injections = 2;
  o.population = 200;
  o.std_tolerance = 1e-9;
  long long outside = 0, seen = 0;
  const Eigen::Vector3d target(5.0, -3.0, 0.5);
  const BatchObjective f = [&](const Eigen::MatrixXd& x, Eigen::VectorXd& out) {
    for (Eigen::Index j = 0; j < x.cols(); ++j) {
      ++seen;
      if ((x.col(j).array() < o.lower.array()).any() || (x.col(j).array() > o.upper.array()).any()) ++outside;
      out[j] = (x.col(j) - target).squaredNorm();
    }
  };
  const auto r = cross_entropy_minimize(f, o);
  EXPECT_EQ(outside, 0);
  EXPECT_EQ(seen, r.evaluations);
  EXPECT_NEAR(r.best_point[0], 1.0, 1e-6);
  EXPECT_NEAR(r.best_point[1], -1.0, 1e-6);
  EXPECT_NEAR(r.best_point[2], 0.5, 1e-6);
}

TEST(CrossEntropy, DeterministicAndThreadCountIndependent) {
  auto o = options(6, 2.0, 3.0);
  o.max_generations = 60;
  o.seed = 1234;
  o.threads = 1;
  const auto a = cross_entropy_minimize(rastrigin, o);
  const auto b = cross_entropy_minimize(rastrigin, o);
  o.threads = 2;
  const auto c = cross_entropy_minimize(rastrigin, o);
  o.threads = 3;
  const auto d = cross_entropy_minimize(rastrigin, o);
  for (const auto* x : {&b, &c, &d}) {
    EXPECT_EQ(x->best_point, a.best_point);  // bit-identical
    EXPECT_EQ(x->best_objective, a.best_objective);
    EXPECT_EQ(x->best_history, a.best_history);
    EXPECT_EQ(x->final_std, a.final_std);
    EXPECT_EQ(x->generations, a.generations);
  }
  o.seed = 1235;
  const auto e = cross_entropy_minimize(rastrigin, o);
  EXPECT_NE(e.best_history, a.best_history);
}

TEST(CrossEntropy, ThreadedObjectiveExceptionPropagates) {
  auto o = options(2, 0.0, 1.0);
  o.threads = 2;
  std::atomic<int> calls{0};
  const TrialObjective f = [&](const Eigen::VectorXd& x) {
    if (++calls == 700) throw std::domain_error("boom");
    return x.squaredNorm();
  };
  EXPECT_THROW(cross_entropy_minimize(f, o), std::domain_error);
}

TEST(CrossEntropy, ProgressOncePerGenerationAndEarlyStop) {
  auto o = options(4, 1.0, 1.0);
  int calls = 0, last = 0;
  long long last_evals = 0;
  auto r = cross_entropy_minimize(sphere, o, [&](const CrossEntropyProgress& p) {
    ++calls;
    EXPECT_EQ(p.generation, last + 1);
    EXPECT_EQ(p.evaluations, last_evals + o.population);
    EXPECT_LE(p.generation_best, p.elite_threshold);
    EXPECT_LE(p.best_objective, p.generation_best);
    last = p.generation, last_evals = p.evaluations;
    return true;
  });
  EXPECT_EQ(calls, r.generations);
  EXPECT_GT(r.generations, 10);

  calls = 0;
  r = cross_entropy_minimize(sphere, o, [&](const CrossEntropyProgress& p) {
    ++calls;
    return p.generation < 5;
  });
  EXPECT_EQ(r.stop_reason, CrossEntropyStop::StoppedByCallback);
  EXPECT_EQ(r.generations, 5);
  EXPECT_EQ(calls, 5);
  EXPECT_EQ(r.evaluations, 5LL * o.population);
}

TEST(CrossEntropy, EliteIsBestCeilFractionWithMleUpdate) {
  // n = 55, fraction 0.1 -> k = ceil(5.5) = 6. No smoothing: the new mean and std must be
  // the plain mean and divisor-k std of the 6 lowest-cost trials of generation 1.
  auto o = options(2, 0.0, 1.0);
  o.population = 55;
  o.mean_smoothing = 1.0;
  o.std_smoothing = 1.0;
  o.max_generations = 1;
  Eigen::MatrixXd first;
  const BatchObjective f = [&](const Eigen::MatrixXd& x, Eigen::VectorXd& out) {
    if (first.size() == 0) first = x;
    out = x.row(0).transpose() + 0.1 * x.row(1).transpose();
  };
  Eigen::VectorXd mean, sd;
  double threshold = 0;
  cross_entropy_minimize(f, o, [&](const CrossEntropyProgress& p) {
    mean = p.mean, sd = p.std, threshold = p.elite_threshold;
    return true;
  });
  std::vector<std::pair<double, int>> c;
  for (int j = 0; j < 55; ++j) c.emplace_back(first(0, j) + 0.1 * first(1, j), j);
  std::sort(c.begin(), c.end());
  Eigen::Vector2d m = Eigen::Vector2d::Zero(), v = Eigen::Vector2d::Zero();
  for (int e = 0; e < 6; ++e) m += first.col(c[e].second);
  m /= 6;
  for (int e = 0; e < 6; ++e) v += (first.col(c[e].second) - m).array().square().matrix();
  v /= 6;
  EXPECT_NEAR(mean[0], m[0], 1e-14);
  EXPECT_NEAR(mean[1], m[1], 1e-14);
  EXPECT_NEAR(sd[0], std::sqrt(v[0]), 1e-14);
  EXPECT_NEAR(sd[1], std::sqrt(v[1]), 1e-14);
  EXPECT_DOUBLE_EQ(threshold, c[5].first);
}

TEST(CrossEntropy, SmoothingBlendsOldAndNew) {
  auto o = options(1, 0.0, 1.0);
  o.population = 20;
  o.mean_smoothing = 0.3;
  o.std_smoothing = 0.6;
  o.max_generations = 1;
  Eigen::MatrixXd first;
  const BatchObjective f = [&](const Eigen::MatrixXd& x, Eigen::VectorXd& out) {
    first = x;
    out = x.row(0).transpose();
  };
  Eigen::VectorXd mean, sd;
  cross_entropy_minimize(f, o, [&](const CrossEntropyProgress& p) {
    mean = p.mean, sd = p.std;
    return true;
  });
  std::vector<double> xs(first.data(), first.data() + 20);
  std::sort(xs.begin(), xs.end());  // k = 2
  const double m = 0.5 * (xs[0] + xs[1]), s = 0.5 * std::abs(xs[1] - xs[0]);
  EXPECT_NEAR(mean[0], 0.3 * m + 0.7 * 0.0, 1e-15);
  EXPECT_NEAR(sd[0], 0.6 * s + 0.4 * 1.0, 1e-15);
}

TEST(CrossEntropy, TargetAndStallStops) {
  auto o = options(3, 4.0, 2.0);
  o.target = 1e-3;
  auto r = cross_entropy_minimize(sphere, o);
  EXPECT_EQ(r.stop_reason, CrossEntropyStop::TargetReached);
  EXPECT_LE(r.best_objective, 1e-3);
  EXPECT_GT(r.best_history[r.best_history.size() - 2], 1e-3);  // stopped at the first generation below

  // Constant cost: the std never converges with full std smoothing off? It does shrink;
  // use a tiny tolerance so only the stall rule can stop the run.
  o = options(3, 0.0, 1.0);
  o.std_tolerance = 0;
  o.stall_generations = 7;
  r = cross_entropy_minimize([](const Eigen::VectorXd&) { return 2.0; }, o);
  EXPECT_EQ(r.stop_reason, CrossEntropyStop::Stalled);
  EXPECT_EQ(r.generations, 8);  // generation 8 compared with generation 1

  o.stall_generations = 0;
  o.max_generations = 25;
  r = cross_entropy_minimize([](const Eigen::VectorXd&) { return 2.0; }, o);
  EXPECT_EQ(r.stop_reason, CrossEntropyStop::MaxGenerations);
  EXPECT_EQ(r.generations, 25);
}

TEST(CrossEntropy, FixedDimensionAndNaNCosts) {
  auto o = options(2, 1.5, 1.0);
  o.initial_std[1] = 0;  // second coordinate fixed at 1.5
  const auto r = cross_entropy_minimize(
      [](const Eigen::VectorXd& x) { return x[0] > 2 ? std::nan("") : (x[0] - 0.25) * (x[0] - 0.25) + x[1]; }, o);
  EXPECT_EQ(r.best_point[1], 1.5);
  EXPECT_NEAR(r.best_point[0], 0.25, 1e-6);
}

TEST(CrossEntropy, ValidationNamesField) {
  auto o = options(2, 0.0, 1.0);
  o.lower = Eigen::Vector2d(-1, 0.5);
  o.upper = Eigen::Vector2d(1, 1);
  try {
    cross_entropy_minimize(sphere, o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("initial_mean[1]"), std::string::npos) << e.what();
  }
  o = options(2, 0.0, 1.0);
  o.initial_std = Eigen::VectorXd::Ones(3);
  EXPECT_THROW(cross_entropy_minimize(sphere, o), std::invalid_argument);
  o = options(2, 0.0, 1.0);
  o.elite_fraction = 0;
  EXPECT_THROW(cross_entropy_minimize(sphere, o), std::invalid_argument);
  o = options(2, 0.0, 1.0);
  const BatchObjective resizes = [](const Eigen::MatrixXd&, Eigen::VectorXd& out) { out.resize(3); };
  EXPECT_THROW(cross_entropy_minimize(resizes, o), std::runtime_error);
}

}  // namespace
}  // namespace roadfleet
