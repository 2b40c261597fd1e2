#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "roadfleet/road/tyre_patch.h"
#include "roadfleet/roughness/iso8608_class.h"

namespace roadfleet {
namespace {

TEST(Iso8608Class, GeneratedClassesAToDOverSeeds) {
  // 100 m at 0.05 m as in the paper, 6 seeds per class.
  double worst = 0;
  for (int c = 0; c < 4; ++c) {
    const auto cls = static_cast<Iso8608Class>(c);
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      const auto p = generate_iso8608_profile(cls, 100.0, 0.05, 100 * static_cast<std::uint64_t>(c) + seed);
      const auto e = estimate_iso8608_class(p);
      const double ratio = e.gd_n0_m3 / iso8608_gd_n0_m3(cls);
      worst = std::max(worst, std::abs(std::log2(ratio)));
      std::printf("class %s seed %llu: Gd(n0) fitted / true %.3f -> %s (band %.3f-%.3f, %zu bins, rms ln res %.2f)\n",
                  to_string(cls).c_str(), static_cast<unsigned long long>(seed), ratio, to_string(e.iso_class).c_str(),
                  e.min_frequency_cycles_per_m, e.max_frequency_cycles_per_m, e.bins, e.rms_log_residual);
      EXPECT_EQ(e.iso_class, cls) << "seed " << seed;
    }
  }
  std::printf("worst |log2(fitted / true)| over classes A-D: %.3f (class limits at 1)\n", worst);
  EXPECT_LT(worst, 0.5);
}

TEST(Iso8608Class, LongProfileFitsGdClosely) {
  const auto p = generate_iso8608_profile(Iso8608Class::C, 1000.0, 0.05, 9);
  Iso8608FitOptions o;
  o.segment_length_m = 50.0;
  const auto e = estimate_iso8608_class(p, o);
  std::printf("class C 1 km: Gd(n0) fitted / true %.4f over %.2f-%.2f cycles/m\n",
              e.gd_n0_m3 / iso8608_gd_n0_m3(Iso8608Class::C), e.min_frequency_cycles_per_m,
              e.max_frequency_cycles_per_m);
  EXPECT_EQ(e.iso_class, Iso8608Class::C);
  EXPECT_NEAR(e.gd_n0_m3 / iso8608_gd_n0_m3(Iso8608Class::C), 1.0, 0.1);
  EXPECT_NEAR(e.min_frequency_cycles_per_m, 0.05, 1e-12);
  EXPECT_NEAR(e.max_frequency_cycles_per_m, 2.0, 1e-12);
}

TEST(Iso8608Class, PaperRoadAfterTyrePatchIsStillA) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const auto p = tyre_patch_filter(generate_iso8608_profile(Iso8608Class::A, 100.0, 0.01, seed));
    const auto e = estimate_iso8608_class(p);
    std::printf("class A + 0.24 m tyre patch, seed %llu: fitted / true %.3f\n", static_cast<unsigned long long>(seed),
                e.gd_n0_m3 / 16e-6);
    EXPECT_EQ(e.iso_class, Iso8608Class::A);
  }
}

TEST(Iso8608Class, RejectsTooShort) {
  const std::vector<double> z(10, 0.0);
  EXPECT_THROW(estimate_iso8608_class(z, 0.05), std::invalid_argument);
  const std::vector<double> y(64, 1.0);
  Iso8608FitOptions o;
  o.min_frequency_cycles_per_m = 5.0;
  o.max_frequency_cycles_per_m = 6.0;
  EXPECT_THROW(estimate_iso8608_class(y, 0.05, o), std::invalid_argument);
}

}  // namespace
}  // namespace roadfleet
