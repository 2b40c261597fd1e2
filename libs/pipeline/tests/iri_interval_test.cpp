// The IRI interval (iri_interval.h, D18) on synthetic sections: a true ISO 8608 profile,
// vehicles that each see it scaled by their own calibration error, passes adding white
// noise; the interval of the mean profile's IRI.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "roadfleet/inverse/drift_removal.h"
#include "roadfleet/pipeline/iri_interval.h"
#include "roadfleet/road/iso8608.h"
#include "roadfleet/roughness/iri.h"

namespace roadfleet {
namespace {

constexpr double kH = 0.05, kLo = -20.0, kHi = 120.0;

struct Synthetic {
  ConsensusResult cr;
  IriIntervalInput in;
  double true_iri = 0;
  Section section;
};

double iri_on(const std::vector<double>& profile, double from, double to) {
  std::vector<double> d, e;
  for (std::size_t j = 0; kLo + kH * static_cast<double>(j) <= to + 1e-9; ++j) {
    const double x = kLo + kH * static_cast<double>(j);
    if (x < from - 1e-9) continue;
    d.push_back(x - from);
    e.push_back(profile[j]);
  }
  return iri_m_per_km(d, e);
}

// V vehicles x passes_each passes; vehicle scale error N(0, scale_sd), pass noise N(0, noise_m).
Synthetic make(std::size_t vehicles, std::size_t passes_each, double scale_sd, double noise_m, std::uint64_t seed) {
  Synthetic s;
  s.section.section_id = "S/fwd/0";
  s.section.start_m = 0.0;
  s.section.end_m = 100.0;
  s.section.road_length_m = 1000.0;
  Iso8608Options o;
  o.start_m = kLo;
  const RoadProfile road = generate_iso8608_profile(Iso8608Class::B, kHi - kLo, kH, seed, o);
  const std::size_t G = static_cast<std::size_t>(std::lround((kHi - kLo) / kH)) + 1;
  const std::vector<double> truth = remove_drift(std::vector<double>(road.elevation_m.begin(), road.elevation_m.begin() + G), kH);
  s.true_iri = iri_on(truth, 0.0, 100.0);
  std::mt19937_64 rng(seed * 7919 + 1);
  std::normal_distribution<double> n01(0.0, 1.0);
  const std::size_t P = vehicles * passes_each;
  s.cr.model = VehicleModel::sprung_mass;
  s.cr.profiles.resize(static_cast<Eigen::Index>(G), static_cast<Eigen::Index>(P));
  for (std::size_t g = 0; g < G; ++g) s.cr.grid_m.push_back(kLo + kH * static_cast<double>(g));
  std::vector<double> mean(G, 0.0);
  for (std::size_t v = 0; v < vehicles; ++v) {
    const double scale = 1.0 + scale_sd * n01(rng);
    for (std::size_t k = 0; k < passes_each; ++k) {
      const std::size_t p = v * passes_each + k;
      for (std::size_t g = 0; g < G; ++g) {
        const double z = scale * truth[g] + noise_m * n01(rng);
        s.cr.profiles(static_cast<Eigen::Index>(g), static_cast<Eigen::Index>(p)) = z;
        mean[g] += z / static_cast<double>(P);
      }
      s.in.pass_vehicle.push_back(v);
      s.in.pass_datum_offset_m.push_back(0.0);
    }
  }
  s.in.report_start_m = 0.0;
  s.in.report_end_m = 100.0;
  s.in.iri_m_per_km = iri_on(remove_drift(mean, kH), 0.0, 100.0);
  s.in.grid_spacing_m = kH;
  return s;
}

IriInterval interval(Synthetic& s, const IriIntervalOptions& o) {
  s.in.consensus = &s.cr;
  return iri_interval(s.section, s.in, o);
}

TEST(IriInterval, IdenticalPassesGiveTheModelErrorOnly) {
  Synthetic s = make(5, 2, 0.0, 0.0, 3);
  IriIntervalOptions o;
  const IriInterval a = interval(s, o);
  EXPECT_NEAR(a.bootstrap_low_m_per_km, s.in.iri_m_per_km, 1e-9);
  EXPECT_NEAR(a.bootstrap_high_m_per_km, s.in.iri_m_per_km, 1e-9);
  EXPECT_NEAR(a.low_m_per_km, s.in.iri_m_per_km * (1 - o.model_error_low), 1e-9);
  EXPECT_NEAR(a.high_m_per_km, s.in.iri_m_per_km * (1 + o.model_error_high), 1e-9);
  EXPECT_EQ(a.replicates, o.replicates);
  // The reported IRI of identical passes is the truth's (up to the report's second drift removal).
  EXPECT_NEAR(s.in.iri_m_per_km, s.true_iri, 1e-3 * s.true_iri);
}

TEST(IriInterval, DeterministicAndWiderWithMoreDisagreement) {
  IriIntervalOptions o;
  o.model_error_low = o.model_error_high = 0.0;
  Synthetic calm = make(6, 2, 0.03, 2e-4, 5), rough = make(6, 2, 0.12, 2e-4, 5);
  const IriInterval a = interval(calm, o), b = interval(calm, o), c = interval(rough, o);
  EXPECT_EQ(a.low_m_per_km, b.low_m_per_km);
  EXPECT_EQ(a.high_m_per_km, b.high_m_per_km);
  for (const IriInterval* i : {&a, &c}) {
    EXPECT_LE(i->low_m_per_km, i->high_m_per_km);
    EXPECT_GT(i->high_m_per_km - i->low_m_per_km, 0.0);
  }
  const double w_calm = (a.high_m_per_km - a.low_m_per_km) / calm.in.iri_m_per_km;
  const double w_rough = (c.high_m_per_km - c.low_m_per_km) / rough.in.iri_m_per_km;
  std::printf("relative width: vehicle scale sd 3 %% -> %.3f, 12 %% -> %.3f\n", w_calm, w_rough);
  EXPECT_GT(w_rough, 2.0 * w_calm);
}

// When every error is independent between vehicles (what the bootstrap resamples), its
// 90 % interval alone holds the truth in most sections.
TEST(IriInterval, BootstrapCoversIndependentVehicleErrors) {
  IriIntervalOptions o;
  o.model_error_low = o.model_error_high = 0.0;
  o.replicates = 100;
  std::size_t covered = 0, n = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    Synthetic s = make(8, 2, 0.08, 1e-4, seed);
    const IriInterval i = interval(s, o);
    covered += s.true_iri >= i.low_m_per_km && s.true_iri <= i.high_m_per_km;
    ++n;
  }
  std::printf("bootstrap-only 90 %% interval holds the truth in %zu of %zu synthetic sections\n", covered, n);
  EXPECT_GE(covered, 30u);  // 75 %; a percentile bootstrap over 8 vehicles runs a little narrow
}

TEST(IriInterval, BadInputIsAClearError) {
  Synthetic s = make(3, 1, 0.0, 0.0, 1);
  s.in.pass_vehicle.pop_back();
  EXPECT_THROW(interval(s, {}), std::invalid_argument);
  Synthetic t = make(3, 1, 0.0, 0.0, 1);
  IriIntervalOptions o;
  o.level = 1.5;
  EXPECT_THROW(interval(t, o), std::invalid_argument);
}

TEST(IriInterval, CombineAddsTheModelErrorInQuadrature) {
  const IriInterval i = combine_iri_interval(2.0, 1.7, 2.4, 0.2, 0.15);
  EXPECT_NEAR(i.low_m_per_km, 2.0 - std::hypot(0.3, 0.4), 1e-12);
  EXPECT_NEAR(i.high_m_per_km, 2.0 + std::hypot(0.4, 0.3), 1e-12);
  // A bootstrap interval that misses the estimate adds nothing on that side.
  const IriInterval j = combine_iri_interval(2.0, 2.1, 2.4, 0.1, 0.0);
  EXPECT_NEAR(j.low_m_per_km, 1.8, 1e-12);
}

}  // namespace
}  // namespace roadfleet
