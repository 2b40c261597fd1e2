#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "roadfleet/optim/truncated_normal.h"

namespace roadfleet {
namespace {

double pdf(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2 * std::numbers::pi); }
double cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

// Sample mean and variance against the closed forms of the truncated normal
// (mean mu + sigma (phi(a) - phi(b)) / Z, Z = Phi(b) - Phi(a)), for every branch of the
// sampler: wide, narrow around 0, near tail (uniform), far tail (exponential), left tail,
// one-sided infinite.
struct Case {
  double mean, std, lo, hi;
};

class TruncatedNormalMoments : public ::testing::TestWithParam<Case> {};

TEST_P(TruncatedNormalMoments, MatchClosedForm) {
  const auto [mu, sd, lo, hi] = GetParam();
  const double a = (lo - mu) / sd, b = (hi - mu) / sd;
  // Tail-safe Z and phi ratios: work on the side away from the bulk.
  const double Z = a > 0 ? cdf(-a) - cdf(-b) : cdf(b) - cdf(a);
  const double pa = std::isfinite(a) ? pdf(a) : 0.0, pb = std::isfinite(b) ? pdf(b) : 0.0;
  const double ta = std::isfinite(a) ? a * pa : 0.0, tb = std::isfinite(b) ? b * pb : 0.0;
  const double mean_z = (pa - pb) / Z;
  const double var_z = 1 + (ta - tb) / Z - mean_z * mean_z;
  TruncatedNormalSampler s(42);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = s(mu, sd, lo, hi);
    ASSERT_GE(x, lo);
    ASSERT_LE(x, hi);
    const double z = (x - mu) / sd;
    sum += z, sum2 += z * z;
  }
  const double m = sum / n, v = sum2 / n - m * m;
  const double se = std::sqrt(var_z / n);
  EXPECT_NEAR(m, mean_z, 5 * se) << "a=" << a << " b=" << b;
  EXPECT_NEAR(v, var_z, 0.02 * var_z) << "a=" << a << " b=" << b;
}

INSTANTIATE_TEST_SUITE_P(Branches, TruncatedNormalMoments,
                         ::testing::Values(Case{0, 1, -INFINITY, INFINITY}, Case{1, 2, -1, 4},
                                           Case{0, 1, -0.3, 0.5}, Case{0, 1, 0.2, 0.9}, Case{0, 1, 3, 3.1},
                                           Case{0, 1, 6, INFINITY}, Case{10, 1, -INFINITY, 2},
                                           Case{0, 1, 8, 9}, Case{5, 0.5, -INFINITY, 4.9}));

TEST(TruncatedNormal, FarTail) {
  // a = 40: the density there underflows (phi(40) ~ 1e-348) but the sampler only uses
  // ratios. Mean of N(0,1) | z > a is the inverse Mills ratio, ~ a + 1/a - 2/a^3.
  TruncatedNormalSampler s(7);
  double sum = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double z = s(0, 1, 40, 45);
    ASSERT_GE(z, 40);
    ASSERT_LE(z, 45);
    sum += z;
  }
  EXPECT_NEAR(sum / n, 40 + 1 / 40.0 - 2 / 64000.0, 2e-4);
}

TEST(TruncatedNormal, DegenerateAndInvalid) {
  TruncatedNormalSampler s(1);
  EXPECT_EQ(s(3.0, 0.0, 0.0, 1.0), 1.0);
  EXPECT_EQ(s(0.5, 2.0, 0.7, 0.7), 0.7);
  EXPECT_THROW(s(0, 1, 1, 0), std::invalid_argument);
  EXPECT_THROW(s(0, -1, 0, 1), std::invalid_argument);
  EXPECT_THROW(s(std::nan(""), 1, 0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace roadfleet
