#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "roadfleet/road/iso8608.h"
#include "roadfleet/road/tyre_patch.h"
#include "roadfleet/signal/psd.h"
#include "roadfleet/signal/statistics.h"

namespace roadfleet {
namespace {

TEST(Iso8608, ClassConstantsAndBounds) {
  EXPECT_DOUBLE_EQ(iso8608_gd_n0_m3(Iso8608Class::A), 16e-6);
  EXPECT_DOUBLE_EQ(iso8608_gd_n0_m3(Iso8608Class::C), 256e-6);
  EXPECT_DOUBLE_EQ(iso8608_gd_n0_m3(Iso8608Class::H), 262144e-6);
  EXPECT_DOUBLE_EQ(iso8608_bounds_m3(Iso8608Class::B).lower_m3, 32e-6);
  EXPECT_DOUBLE_EQ(iso8608_bounds_m3(Iso8608Class::B).upper_m3, 128e-6);
  EXPECT_EQ(iso8608_class_from_gd(1e-9), Iso8608Class::A);
  EXPECT_EQ(iso8608_class_from_gd(32e-6), Iso8608Class::A);
  EXPECT_EQ(iso8608_class_from_gd(33e-6), Iso8608Class::B);
  EXPECT_EQ(iso8608_class_from_gd(300e-6), Iso8608Class::C);
  EXPECT_EQ(iso8608_class_from_gd(10.0), Iso8608Class::H);
  EXPECT_THROW(iso8608_class_from_gd(0.0), std::invalid_argument);
  EXPECT_THROW(iso8608_class_from_gd(NAN), std::invalid_argument);
  EXPECT_DOUBLE_EQ(iso8608_gd_m3(16e-6, 1.0), 16e-8);  // (1/0.1)^-2
}

TEST(Iso8608, ParseAndFormat) {
  for (int i = 0; i < kIso8608ClassCount; ++i) {
    const auto c = static_cast<Iso8608Class>(i);
    EXPECT_EQ(parse_iso8608_class(to_string(c)), c);
  }
  EXPECT_EQ(parse_iso8608_class(" d "), Iso8608Class::D);
  EXPECT_EQ(to_char(Iso8608Class::H), 'H');
  EXPECT_THROW(parse_iso8608_class("I"), std::invalid_argument);
  EXPECT_THROW(parse_iso8608_class("AB"), std::invalid_argument);
  EXPECT_THROW(parse_iso8608_class(""), std::invalid_argument);
}

TEST(Iso8608, GeneratedPsdMatchesClass) {
  // 2 km of class C at 0.05 m; Welch segments of 2048 samples (102.4 m, dn ~ 0.0098).
  const auto p = generate_iso8608_profile(Iso8608Class::C, 2000.0, 0.05, 7);
  ASSERT_EQ(p.size(), 40001u);
  const Psd psd = welch_psd(p.elevation_m, p.spacing_m, 2048, WelchDetrend::Linear);
  const double gd0 = iso8608_gd_n0_m3(Iso8608Class::C);
  // Octave bands from 0.05 to 6.4 cycles/m: mean of PSD / Gd(n) within 15 %.
  double worst = 0;
  for (double lo = 0.05; lo < 6.4; lo *= 2) {
    double ratio = 0;
    int count = 0;
    for (std::size_t k = 0; k < psd.frequency.size(); ++k) {
      const double n = psd.frequency[k];
      if (n >= lo && n < 2 * lo) {
        ratio += psd.density[k] / iso8608_gd_m3(gd0, n);
        ++count;
      }
    }
    ASSERT_GT(count, 0);
    ratio /= count;
    std::printf("octave %.3f-%.3f cycles/m: PSD/Gd = %.3f (%d bins)\n", lo, 2 * lo, ratio, count);
    worst = std::max(worst, std::abs(std::log(ratio)));
    EXPECT_NEAR(ratio, 1.0, 0.15) << "octave from " << lo;
  }
  std::printf("worst octave |ln(PSD/Gd)| = %.3f\n", worst);
}

TEST(Iso8608, DeterministicBySeedAndBandLimited) {
  const auto a = generate_iso8608_profile(Iso8608Class::A, 100.0, 0.05, 123);
  const auto b = generate_iso8608_profile(Iso8608Class::A, 100.0, 0.05, 123);
  const auto c = generate_iso8608_profile(Iso8608Class::A, 100.0, 0.05, 124);
  ASSERT_EQ(a.size(), 2001u);
  EXPECT_DOUBLE_EQ(a.end_m(), 100.0);
  EXPECT_EQ(a.elevation_m, b.elevation_m);
  EXPECT_NE(a.elevation_m, c.elevation_m);
  EXPECT_LT(std::abs(correlation(a.elevation_m, c.elevation_m)), 0.5);
  // class B has twice the amplitude of A for the same seed (Gd 4x)
  const auto b2 = generate_iso8608_profile(Iso8608Class::B, 100.0, 0.05, 123);
  for (std::size_t i = 0; i < a.size(); i += 97) EXPECT_NEAR(b2.elevation_m[i], 2 * a.elevation_m[i], 1e-15);

  Iso8608Options o;
  o.min_frequency_cycles_per_m = 0.5;
  o.max_frequency_cycles_per_m = 2.0;
  o.start_m = 10.0;
  const auto band = generate_iso8608_profile(Iso8608Class::D, 500.0, 0.05, 5, o);
  EXPECT_DOUBLE_EQ(band.start_m, 10.0);
  const Psd psd = welch_psd(band.elevation_m, 0.05, 1024, WelchDetrend::Linear);
  const double in = band_power(psd, 0.5, 2.0), out = band_power(psd, 3.0, 10.0) + band_power(psd, 0.0, 0.3);
  EXPECT_LT(out / in, 1e-3);
  // variance = integral of Gd over the band = Gd0 n0^2 (1/lo - 1/hi); one 500 m
  // realisation scatters by ~4 %, so average 8 seeds (measured mean ratio 0.987).
  const double expected = iso8608_gd_n0_m3(Iso8608Class::D) * 0.01 * (1 / 0.5 - 1 / 2.0);
  double ratio = 0;
  for (std::uint64_t seed = 0; seed < 8; ++seed)
    ratio += variance(generate_iso8608_profile(Iso8608Class::D, 500.0, 0.05, seed, o).elevation_m) / expected / 8;
  std::printf("variance / integral of Gd over 0.5-2 cycles/m, mean of 8 seeds: %.4f\n", ratio);
  EXPECT_NEAR(ratio, 1.0, 0.04);
  EXPECT_THROW(generate_iso8608_profile(Iso8608Class::A, 0.0, 0.05, 1), std::invalid_argument);
  EXPECT_THROW(generate_iso8608_profile(Iso8608Class::A, 10.0, -1, 1), std::invalid_argument);
}

TEST(RoadProfile, LinearInterpolationAndRange) {
  RoadProfile p{5.0, 0.5, {0.0, 1.0, 3.0}};
  EXPECT_DOUBLE_EQ(p.end_m(), 6.0);
  EXPECT_DOUBLE_EQ(p.at(5.0), 0.0);
  EXPECT_DOUBLE_EQ(p.at(5.25), 0.5);
  EXPECT_DOUBLE_EQ(p.at(5.75), 2.0);
  EXPECT_DOUBLE_EQ(p.at(6.0), 3.0);
  EXPECT_THROW(p.at(4.9), std::out_of_range);
  EXPECT_THROW(p.at(6.1), std::out_of_range);
}

TEST(TyrePatch, ConstantAndRampExactIncludingEnds) {
  std::vector<double> ramp(500), flat(500, 2.5);
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = 1.0 + 0.003 * static_cast<double>(i);
  for (double dx : {0.01, 0.02, 0.05, 0.07}) {
    const auto r = moving_average(ramp, dx, kTyrePatchLength_m);
    const auto f = moving_average(flat, dx, kTyrePatchLength_m);
    for (std::size_t i = 0; i < ramp.size(); ++i) {
      ASSERT_NEAR(r[i], ramp[i], 1e-12) << "dx " << dx << " i " << i;
      ASSERT_NEAR(f[i], 2.5, 1e-12);
    }
  }
}

TEST(TyrePatch, RemovesItsOwnWavelengthKeepsLongOnes) {
  const double dx = 0.01;
  std::vector<double> s024(4000), s10(4000);
  for (std::size_t i = 0; i < s024.size(); ++i) {
    const double x = dx * static_cast<double>(i);
    s024[i] = std::sin(2 * std::numbers::pi * x / 0.24 + 0.4);
    s10[i] = std::sin(2 * std::numbers::pi * x / 10.0 + 0.4);
  }
  const auto y = moving_average(s024, dx, kTyrePatchLength_m);
  const auto z = moving_average(s10, dx, kTyrePatchLength_m);
  const std::span<const double> iy(y.data() + 50, 3900), iz(z.data() + 50, 3900), iz0(s10.data() + 50, 3900);
  std::printf("0.24 m sine after the 0.24 m filter, dx 0.01: rms %.2e\n", rms(iy));
  EXPECT_LT(rms(iy), 1e-12);
  // sinc(0.24/10) = 0.99905 on a 10 m wavelength
  EXPECT_NEAR(rms(iz) / rms(iz0), std::sin(std::numbers::pi * 0.024) / (std::numbers::pi * 0.024), 1e-4);
  // non-integer window (0.24 / 0.05 = 4.8 samples): still near zero
  std::vector<double> c(1000);
  for (std::size_t i = 0; i < c.size(); ++i) c[i] = std::sin(2 * std::numbers::pi * 0.05 * static_cast<double>(i) / 0.24);
  const auto yc = moving_average(c, 0.05, kTyrePatchLength_m);
  const double rc = rms(std::span<const double>(yc.data() + 10, 980));
  std::printf("0.24 m sine after the 0.24 m filter, dx 0.05: rms %.3f of %.3f\n", rc, rms(c));
  EXPECT_LT(rc, 0.1 * rms(c));
}

TEST(TyrePatch, IrregularMatchesUniformAndProfileOverload) {
  const auto p = generate_iso8608_profile(Iso8608Class::B, 20.0, 0.02, 3);
  const auto x = p.chainages_m();
  const auto a = moving_average(x, p.elevation_m, 0.24);
  const auto b = tyre_patch_filter(p);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_NEAR(a[i], b.elevation_m[i], 1e-12);
  EXPECT_LT(rms(b.elevation_m), rms(p.elevation_m));
  const std::vector<double> bad{0.0, 0.1, 0.1};
  EXPECT_THROW(moving_average(bad, std::vector<double>(3, 0.0), 0.24), std::invalid_argument);
}

}  // namespace
}  // namespace roadfleet
