// band_snr (noise_floor.h): the noise floor and the band's signal-to-noise read off a
// signal's own spectrum, on signals whose answer is known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "roadfleet/inverse/noise_floor.h"

namespace roadfleet {
namespace {

std::vector<double> white_noise(std::size_t n, double sigma, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, sigma);
  std::vector<double> x(n);
  for (double& v : x) v = g(rng);
  return x;
}

TEST(BandSnr, WhiteNoiseHasNoSignalAndItsOneSidedDensity) {
  const double fs = 1000.0, sigma = 0.02;
  const auto x = white_noise(40000, sigma, 7);
  const BandSnr r = band_snr(x, 1.0 / fs, 10.0, 12.0);
  EXPECT_NEAR(r.noise_density, 2 * sigma * sigma / fs, 0.05 * 2 * sigma * sigma / fs);  // one-sided: 2 sigma^2 / fs
  EXPECT_LT(std::abs(r.snr), 0.3);
}

TEST(BandSnr, ASineInTheBandStandsAboveTheNoiseByItsPowerOverTheBand) {
  const double fs = 1000.0, sigma = 0.01, amplitude = 0.01, f0 = 11.0;
  auto x = white_noise(40000, sigma, 3);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] += amplitude * std::sin(2 * std::numbers::pi * f0 * i / fs);
  const BandSnr r = band_snr(x, 1.0 / fs, 10.0, 12.0);
  // Sine power A^2/2 spread over the ~2 Hz band, against N = 2 sigma^2 / fs: about 125.
  const double expected = (amplitude * amplitude / 2 / 2.0) / (2 * sigma * sigma / fs);
  EXPECT_GT(r.snr, 0.6 * expected);
  EXPECT_LT(r.snr, 1.4 * expected);
  // The same sine 10x weaker in power: the ratio follows.
  auto y = white_noise(40000, sigma, 3);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] += amplitude / std::sqrt(10.0) * std::sin(2 * std::numbers::pi * f0 * i / fs);
  EXPECT_NEAR(band_snr(y, 1.0 / fs, 10.0, 12.0).snr / r.snr, 0.1, 0.04);
}

TEST(BandSnr, RejectsABandInsideTheNoiseBandAndShortSignals) {
  const auto x = white_noise(4000, 1.0, 1);
  EXPECT_THROW(band_snr(x, 1e-3, 200.0, 320.0), std::invalid_argument);  // above 0.3 fs
  EXPECT_THROW(band_snr(x, 1e-3, 12.0, 10.0), std::invalid_argument);
  EXPECT_THROW(band_snr(std::vector<double>(100, 0.0), 1e-3, 10.0, 12.0), std::invalid_argument);
  EXPECT_THROW(band_snr(x, 0.0, 10.0, 12.0), std::invalid_argument);
}

}  // namespace
}  // namespace roadfleet
