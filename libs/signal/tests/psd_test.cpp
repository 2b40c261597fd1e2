#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "roadfleet/signal/psd.h"
#include "roadfleet/signal/statistics.h"

namespace roadfleet {
namespace {

TEST(WelchPsd, FrequencyAxisAndSegments) {
  const std::vector<double> x(1000, 1.0);
  const Psd p = welch_psd(x, 0.05, 200);
  ASSERT_EQ(p.frequency.size(), 101u);
  EXPECT_EQ(p.segment_length, 200u);
  EXPECT_EQ(p.segment_count, 9u);  // hops of 100 samples: starts 0..800
  EXPECT_DOUBLE_EQ(p.frequency[1], 1.0 / (200 * 0.05));
  EXPECT_DOUBLE_EQ(p.frequency.back(), 10.0);  // Nyquist 1/(2 spacing)
  // a constant has no power left after the per-segment mean removal
  for (double d : p.density) EXPECT_NEAR(d, 0.0, 1e-24);
}

TEST(WelchPsd, WhiteNoiseLevelAndIntegralEqualVariance) {
  const double sigma = 0.3, spacing = 0.01;
  std::mt19937_64 rng(42);
  std::normal_distribution<double> nd(0.0, sigma);
  std::vector<double> x(200000);
  for (double& v : x) v = nd(rng);
  const Psd p = welch_psd(x, spacing, 512);
  const double total = band_power(p, 0.0, 1.0 / (2 * spacing));
  EXPECT_NEAR(total / variance(x), 1.0, 0.01);
  // flat one-sided level 2 sigma^2 spacing
  double mean_level = 0;
  for (std::size_t k = 1; k + 1 < p.density.size(); ++k) mean_level += p.density[k];
  mean_level /= static_cast<double>(p.density.size() - 2);
  EXPECT_NEAR(mean_level / (2 * sigma * sigma * spacing), 1.0, 0.01);
}

TEST(WelchPsd, SinePowerAtItsFrequency) {
  // amplitude 2 sine at 0.5 cycles/m sampled every 0.05 m: power a^2/2 = 2 around 0.5
  const double spacing = 0.05, a = 2.0, f = 0.5;
  std::vector<double> x(8000);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = a * std::sin(2 * std::numbers::pi * f * spacing * static_cast<double>(i) + 0.3);
  for (WelchDetrend d : {WelchDetrend::None, WelchDetrend::Mean, WelchDetrend::Linear}) {
    const Psd p = welch_psd(x, spacing, 400, d);  // df = 0.05
    EXPECT_NEAR(band_power(p, f - 0.11, f + 0.11), a * a / 2, 0.01 * a * a / 2);
    EXPECT_NEAR(band_power(p, 0.0, 10.0), a * a / 2, 0.01 * a * a / 2);
    // the peak bin is the sine's
    std::size_t kmax = 0;
    for (std::size_t k = 0; k < p.density.size(); ++k)
      if (p.density[k] > p.density[kmax]) kmax = k;
    EXPECT_NEAR(p.frequency[kmax], f, 1e-12);
  }
}

TEST(WelchPsd, LinearDetrendRemovesRamp) {
  std::vector<double> x(1024);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 5.0 + 0.01 * static_cast<double>(i);
  const Psd p = welch_psd(x, 0.1, 256, WelchDetrend::Linear);
  for (double d : p.density) EXPECT_LT(d, 1e-20);
}

TEST(WelchPsd, RejectsBadInput) {
  const std::vector<double> x(3, 0.0);
  EXPECT_THROW(welch_psd(x, 0.1, 256), std::invalid_argument);
  const std::vector<double> y(100, 0.0);
  EXPECT_THROW(welch_psd(y, 0.0, 16), std::invalid_argument);
  EXPECT_EQ(welch_psd(y, 0.1, 1000).segment_length, 100u);  // clamped
}

}  // namespace
}  // namespace roadfleet
