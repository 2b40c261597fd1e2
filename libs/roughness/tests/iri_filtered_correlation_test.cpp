#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "roadfleet/road/iso8608.h"
#include "roadfleet/roughness/iri.h"
#include "roadfleet/roughness/iri_filtered_correlation.h"

namespace roadfleet {
namespace {

RoadProfile class_b_truth() {
  Iso8608Options o;
  o.start_m = -20.0;
  return generate_iso8608_profile(Iso8608Class::B, 160.0, 0.02, 7, o);
}

struct Stretch {
  std::vector<double> x, y;
};

// The truth on [from, to] at 0.05 m, read at chainage + shift_m and scaled.
Stretch sample(const RoadProfile& truth, double from, double to, double shift_m = 0.0, double scale = 1.0) {
  Stretch s;
  for (double x = from; x <= to + 1e-9; x += 0.05) {
    s.x.push_back(x);
    s.y.push_back(scale * truth.at(x + shift_m));
  }
  return s;
}

TEST(IriFilteredSlope, RectifiedMeanIsTheIri) {
  const RoadProfile p = class_b_truth();
  const auto x = p.chainages_m();
  const std::vector<double> slope = iri_filtered_slope(x, p.elevation_m);
  ASSERT_EQ(slope.size(), x.size());
  EXPECT_EQ(slope[0], 0.0);
  double acc = 0;
  for (std::size_t i = 1; i < x.size(); ++i) acc += std::abs(slope[i]) * (x[i] - x[i - 1]);
  EXPECT_NEAR(1000 * acc / (x.back() - x.front()), iri_m_per_km(p), 1e-9);
}

TEST(IriFilteredCorrelation, IdenticalProfilesGiveOneAtZeroOffset) {
  const RoadProfile truth = class_b_truth();
  const Stretch s = sample(truth, 10.0, 110.0);
  for (bool reverse : {false, true}) {
    const auto c = iri_filtered_correlation(s.x, s.y, truth, reverse);
    EXPECT_NEAR(c.rho, 1.0, 1e-12) << reverse;
    EXPECT_EQ(c.best_offset_m, 0.0) << reverse;
  }
}

TEST(IriFilteredCorrelation, HalfAmplitudeGivesPointEight) {
  // 2 s / (1 + s^2) at s = 0.5: shape alone does not make rho 1.
  const RoadProfile truth = class_b_truth();
  const Stretch s = sample(truth, 10.0, 110.0, 0.0, 0.5);
  const auto c = iri_filtered_correlation(s.x, s.y, truth);
  EXPECT_NEAR(c.rho, 0.8, 1e-9);
  EXPECT_EQ(c.best_offset_m, 0.0);
}

TEST(IriFilteredCorrelation, FindsTheDatumOffsetWithItsSign) {
  // estimate(x) = truth(x + 1.2): the estimate's chainage reads 1.2 m short, d = +1.2.
  const RoadProfile truth = class_b_truth();
  for (double shift : {1.2, -2.35}) {
    const Stretch s = sample(truth, 10.0, 110.0, shift);
    for (bool reverse : {false, true}) {
      const auto c = iri_filtered_correlation(s.x, s.y, truth, reverse);
      EXPECT_NEAR(c.best_offset_m, shift, 1e-9) << shift << " reverse " << reverse;
      EXPECT_NEAR(c.rho, 1.0, 1e-9) << shift << " reverse " << reverse;
    }
  }
  // Off the grid (0.02 m past a 0.05 m step): the nearest step, rho still high.
  const Stretch s = sample(truth, 10.0, 110.0, 1.22);
  const auto c = iri_filtered_correlation(s.x, s.y, truth);
  EXPECT_NEAR(c.best_offset_m, 1.2, 1e-9);
  EXPECT_GT(c.rho, 0.95);
  EXPECT_LT(c.rho, 1.0);
}

TEST(IriFilteredCorrelation, WhiteNoiseDoesNotCorrelate) {
  const RoadProfile truth = class_b_truth();
  Stretch s = sample(truth, 10.0, 110.0);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 2e-3);
  for (double& v : s.y) v = noise(rng);
  const auto c = iri_filtered_correlation(s.x, s.y, truth);
  EXPECT_LT(c.rho, 0.2);
  EXPECT_LE(std::abs(c.best_offset_m), 3.0 + 1e-9);
}

TEST(IriFilteredCorrelation, OffsetsOutsideTheReferenceAreSkipped) {
  // The truth starts at -20 m: at an estimate starting at -19 m only d >= -1 m fit.
  const RoadProfile truth = class_b_truth();
  const Stretch s = sample(truth, -19.0, 60.0, -0.5);
  const auto c = iri_filtered_correlation(s.x, s.y, truth);
  EXPECT_NEAR(c.best_offset_m, -0.5, 1e-9);
  const Stretch outside = sample(truth, -19.0, 60.0);
  Stretch shifted = outside;
  for (double& x : shifted.x) x -= 10.0;  // [-29, 50]: no offset within 3 m fits
  EXPECT_THROW(iri_filtered_correlation(shifted.x, shifted.y, truth), std::invalid_argument);
}

}  // namespace
}  // namespace roadfleet
