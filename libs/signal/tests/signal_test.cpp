#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <tuple>

#include <unsupported/Eigen/FFT>

#include "roadfleet/signal/band_pass.h"
#include "roadfleet/signal/butterworth.h"
#include "roadfleet/signal/cross_correlation.h"
#include "roadfleet/signal/detrend.h"
#include "roadfleet/signal/noise_power.h"
#include "roadfleet/signal/resample.h"
#include "roadfleet/signal/statistics.h"
#include "../src/fft_plans.h"  // private: the FFT lengths the transforms choose

namespace roadfleet {
namespace {

std::vector<double> sine(double f_hz, double fs, std::size_t n) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = std::sin(2 * std::numbers::pi * f_hz * static_cast<double>(i) / fs);
  return x;
}

TEST(Butterworth, LowpassZeroPhaseGainAtCutoffIsHalf) {
  const double fs = 1000, fc = 50;
  const auto sos = butterworth_lowpass(4, fc, fs);
  const auto x = sine(fc, fs, 20000);
  const auto y = filtfilt(sos, x);
  // interior amplitude, |H|^2 = 0.5 at the cut-off
  const std::span<const double> mid(y.data() + 5000, 10000);
  EXPECT_NEAR(rms(mid) * std::sqrt(2.0), 0.5, 5e-3);
  // no phase shift: the peak of the output lines up with the input
  EXPECT_GT(correlation(mid, std::span<const double>(x.data() + 5000, 10000)), 0.999);
}

TEST(Butterworth, FiltfiltEachIsFiltfiltOfEachBitForBit) {
  // Lanes of four signals of one length, the rest one by one, lengths mixed.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0, 1);
  std::vector<std::vector<double>> signals;
  for (std::size_t n : {3000u, 3000u, 37u, 3000u, 3000u, 3000u, 1u, 37u, 3000u, 0u}) {
    std::vector<double> x(n);
    for (double& v : x) v = noise(rng);
    signals.push_back(x);
  }
  const auto sos = butterworth_highpass(4, 0.01, 20.0);
  const auto each = filtfilt_each(sos, signals);
  ASSERT_EQ(each.size(), signals.size());
  for (std::size_t s = 0; s < signals.size(); ++s) EXPECT_EQ(each[s], filtfilt(sos, signals[s])) << "signal " << s;
}

TEST(Butterworth, PassbandAndStopband) {
  const double fs = 1000;
  const auto sos = butterworth_lowpass(4, 50, fs);
  const auto pass = filtfilt(sos, sine(10, fs, 20000));
  const auto stop = filtfilt(sos, sine(200, fs, 20000));
  EXPECT_NEAR(rms(std::span<const double>(pass.data() + 5000, 10000)) * std::sqrt(2.0), 1.0, 1e-3);
  EXPECT_LT(rms(std::span<const double>(stop.data() + 5000, 10000)) * std::sqrt(2.0), 1e-4);
  const auto hp = butterworth_highpass(4, 50, fs);
  const auto hpass = filtfilt(hp, sine(200, fs, 20000));
  EXPECT_NEAR(rms(std::span<const double>(hpass.data() + 5000, 10000)) * std::sqrt(2.0), 1.0, 1e-3);
}

TEST(Butterworth, RejectsBadDesign) {
  EXPECT_THROW(butterworth_lowpass(3, 10, 100), std::invalid_argument);
  EXPECT_THROW(butterworth_lowpass(4, 60, 100), std::invalid_argument);
}

TEST(Detrend, RemovesQuadraticExactly) {
  std::vector<double> x(1000);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 3.0 + 0.01 * i - 2e-5 * i * i;
  const auto d = detrend_polynomial(x, 2);
  EXPECT_LT(rms(d), 1e-10);
}

TEST(BandPass, KeepsInBandDropsOutOfBand) {
  const double dx = 0.05;
  const std::size_t n = 4000;  // 200 m
  std::vector<double> in_band(n), out_band(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = dx * static_cast<double>(i);
    in_band[i] = std::sin(2 * std::numbers::pi * x / 5.0);
    out_band[i] = std::sin(2 * std::numbers::pi * x / 100.0) + std::sin(2 * std::numbers::pi * x / 0.2);
  }
  std::vector<double> sum(n);
  for (std::size_t i = 0; i < n; ++i) sum[i] = in_band[i] + out_band[i];
  EXPECT_LT(band_error(sum, in_band, dx), 0.05);
  EXPECT_GT(band_correlation(sum, in_band, dx), 0.99);
}

TEST(BandPass, AnyLengthMatchesTheDirectTransform) {
  // Lengths with a large prime factor (3001, 2 x 1499 + 1) take the chirp-z path; the
  // result must equal the plain transform of the even extension (Eigen's kissfft, slow
  // for these sizes) up to round-off; a power of two takes the plain path.
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1e-3);
  for (std::size_t n : {3001u, 2999u, 1024u, 701u, 97u, 64u}) {
    std::vector<double> x(n);
    for (auto& v : x) v = g(rng);
    const auto got = band_pass_wavelength(x, 0.05, 1.0, 30.0);
    const auto d = detrend_polynomial(x, 1);
    std::vector<double> ext(2 * n);
    for (std::size_t i = 0; i < n; ++i) ext[i] = ext[2 * n - 1 - i] = d[i];
    Eigen::FFT<double> fft;
    std::vector<std::complex<double>> spec;
    fft.fwd(spec, ext);
    const double length_m = 0.05 * static_cast<double>(2 * n);
    for (std::size_t k = 0; k < spec.size(); ++k) {
      const std::size_t kk = k <= n ? k : 2 * n - k;
      const double wl = kk == 0 ? INFINITY : length_m / static_cast<double>(kk);
      if (wl < 1.0 || wl > 30.0) spec[k] = 0.0;
    }
    std::vector<double> want;
    fft.inv(want, spec);
    double max_err = 0, max_val = 0;
    for (std::size_t i = 0; i < n; ++i) {
      max_err = std::max(max_err, std::abs(got[i] - want[i]));
      max_val = std::max(max_val, std::abs(want[i]));
    }
    EXPECT_GT(max_val, 1e-4) << n;
    EXPECT_LT(max_err, 1e-10 * max_val) << n;
  }
}

TEST(FftLength, SmallestEvenWithFactorsTwoThreeFive) {
  const auto smooth_even = [](std::size_t m) {
    if (m % 2) return false;
    for (std::size_t p : {2u, 3u, 5u})
      while (m % p == 0) m /= p;
    return m == 1;
  };
  for (std::size_t n = 1; n <= 5000; ++n) {
    std::size_t want = n;
    while (!smooth_even(want)) ++want;
    ASSERT_EQ(fft::fast_length_at_least(n), want) << n;
  }
  EXPECT_EQ(fft::fast_length_at_least(2799), 2880u);  // a Bluestein length: 4 096 as a power of two
}

// A road-like profile (random walk: power ~ k^-2) plus a noise whose power rises with the
// wavenumber (white noise differenced: an inverse's amplified noise), and an independent
// draw of that noise: the result's rms in the 0.5-4 m band is the road's within 10 %
// (the raw profile's 1.41 x; seeds 1-7: 0.95-1.12 x), and the long waves, where the noise is negligible, stay.
TEST(NoisePower, SubtractionLeavesTheRoadsPowerInTheBand) {
  const std::size_t n = 2400;
  const double h = 0.05;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto noise = [&] {
    std::vector<double> w(n + 1), out(n);
    for (double& v : w) v = normal(rng);
    for (std::size_t i = 0; i < n; ++i) out[i] = 2.4e-3 * (w[i + 1] - w[i]);
    return out;
  };
  std::vector<double> road(n);
  double y = 0;
  for (double& v : road) v = (y += 2e-4 * normal(rng));
  road = detrend_polynomial(road, 1);
  const std::vector<double> n1 = noise(), n2 = noise();
  std::vector<double> measured(n);
  for (std::size_t i = 0; i < n; ++i) measured[i] = road[i] + n1[i];
  const std::vector<double> net = subtract_noise_power(measured, n2);
  const auto band_rms = [&](const std::vector<double>& v, double lo, double hi) {
    return rms(band_pass_wavelength(v, h, lo, hi));
  };
  const double road_band = band_rms(road, 0.5, 4.0);
  EXPECT_GT(band_rms(measured, 0.5, 4.0) / road_band, 1.3);
  EXPECT_NEAR(band_rms(net, 0.5, 4.0) / road_band, 1.0, 0.10);
  EXPECT_NEAR(band_rms(net, 10.0, 60.0) / band_rms(road, 10.0, 60.0), 1.0, 0.02);
  // A draw of zeros (noise-free passes) changes nothing.
  EXPECT_EQ(subtract_noise_power(measured, std::vector<double>(n, 0.0)), measured);
  EXPECT_THROW(subtract_noise_power(measured, std::vector<double>(n - 1, 0.0)), std::invalid_argument);
}

TEST(NoisePower, PassPowerRestoresWhatTheMeanOfShiftedPassesLoses) {
  // Six passes of one road, each shifted by a few decimetres (a registration error) and
  // carrying its own noise: their mean loses the short wavelengths where the shifts put
  // them out of phase; scaled to the passes' power net of their noise it has the road's.
  const std::size_t n = 2400, P = 6;
  const double h = 0.05;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> road(n + 200);
  double y = 0;
  for (double& v : road) v = (y += 2e-4 * normal(rng));
  const auto noise = [&] {
    std::vector<double> w(n + 1), out(n);
    for (double& v : w) v = normal(rng);
    for (std::size_t i = 0; i < n; ++i) out[i] = 1.2e-3 * (w[i + 1] - w[i]);
    return out;
  };
  const std::vector<int> shift_samples{0, 2, -2, 3, -3, 1};  // 0.1 m rms
  std::vector<std::vector<double>> passes(P), draws(P);
  std::vector<double> mean(n, 0.0), truth(n);
  for (std::size_t i = 0; i < n; ++i) truth[i] = road[i + 100];
  truth = detrend_polynomial(truth, 1);
  for (std::size_t p = 0; p < P; ++p) {
    const std::vector<double> e = noise();
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = road[static_cast<std::size_t>(static_cast<int>(i) + 100 + shift_samples[p])] + e[i];
    passes[p] = detrend_polynomial(x, 1);
    draws[p] = noise();
    for (std::size_t i = 0; i < n; ++i) mean[i] += passes[p][i] / static_cast<double>(P);
  }
  const auto band_rms = [&](const std::vector<double>& v, double lo, double hi) {
    return rms(band_pass_wavelength(v, h, lo, hi));
  };
  const double road_band = band_rms(truth, 0.5, 2.0);
  EXPECT_LT(band_rms(mean, 0.5, 2.0) / road_band, 0.9);
  const std::vector<double> matched = match_pass_power(mean, passes, draws);
  EXPECT_NEAR(band_rms(matched, 0.5, 2.0) / road_band, 1.0, 0.08);
  EXPECT_NEAR(band_rms(matched, 10.0, 60.0) / band_rms(truth, 10.0, 60.0), 1.0, 0.03);
  EXPECT_THROW(match_pass_power(mean, passes, std::span(draws).first(P - 1)), std::invalid_argument);
  // Half the weight: the geometric mean of the two powers, so the amplitude's square root.
  PassPowerOptions half;
  half.weight = 0.5;
  const double half_band = band_rms(match_pass_power(mean, passes, draws, {}, half), 0.5, 2.0);
  EXPECT_NEAR(half_band, std::sqrt(band_rms(mean, 0.5, 2.0) * band_rms(matched, 0.5, 2.0)), 0.02 * half_band);
  PassPowerOptions none;
  none.weight = 0;
  EXPECT_EQ(match_pass_power(mean, passes, draws, {}, none), mean);
  none.weight = 1.5;
  EXPECT_THROW(match_pass_power(mean, passes, draws, {}, none), std::invalid_argument);
}

TEST(CrossCorrelation, LaggedProductsEqualTheDirectSums) {
  // Unequal lengths, lags beyond the shorter signal's end, a prime length: every lag's sum
  // over the overlap, terms outside either signal zero.
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 1e-3);
  for (auto [na, nb, K] : {std::tuple{2801u, 2799u, 200u}, std::tuple{500u, 500u, 30u}, std::tuple{40u, 97u, 60u}}) {
    std::vector<double> a(na), b(nb);
    for (auto& v : a) v = g(rng);
    for (auto& v : b) v = g(rng);
    const auto c = lagged_products(a, b, K);
    ASSERT_EQ(c.size(), 2 * K + 1);
    double max_err = 0, max_val = 0;
    for (long k = -static_cast<long>(K); k <= static_cast<long>(K); ++k) {
      double want = 0;
      for (long j = 0; j < static_cast<long>(na); ++j)
        if (j + k >= 0 && j + k < static_cast<long>(nb)) want += a[j] * b[j + k];
      max_err = std::max(max_err, std::abs(c[k + K] - want));
      max_val = std::max(max_val, std::abs(want));
    }
    EXPECT_GT(max_val, 1e-6) << na;
    EXPECT_LT(max_err, 1e-13 * max_val) << na;
  }
}

TEST(Statistics, RobustSigmaIsTheScaledMedianDeviation) {
  EXPECT_TRUE(std::isnan(robust_sigma(std::vector<double>{})));
  EXPECT_EQ(robust_sigma(std::vector<double>{3.0}), 0.0);
  // median 2.5, deviations {1.5, 0.5, 0.5, 97.5}: median 1; the outlier does not move it.
  EXPECT_DOUBLE_EQ(robust_sigma(std::vector<double>{1.0, 2.0, 3.0, 100.0}), 1.4826);
}

TEST(Resample, LinearAndNanOutside) {
  const std::vector<double> x{0, 1, 2}, y{0, 10, 40};
  const std::vector<double> q{-1, 0.5, 1.5, 2, 3};
  const auto r = interpolate_linear(x, y, q);
  EXPECT_TRUE(std::isnan(r[0]));
  EXPECT_DOUBLE_EQ(r[1], 5);
  EXPECT_DOUBLE_EQ(r[2], 25);
  EXPECT_DOUBLE_EQ(r[3], 40);
  EXPECT_TRUE(std::isnan(r[4]));
}

}  // namespace
}  // namespace roadfleet
