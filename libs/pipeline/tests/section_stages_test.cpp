// Tests of the section solve's stages: calibration book, eligibility, alignment, report.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "roadfleet/pipeline/calibration_book.h"
#include "roadfleet/pipeline/section_alignment.h"
#include "roadfleet/pipeline/section_eligibility.h"
#include "roadfleet/pipeline/section_report.h"
#include "roadfleet/pipeline/section_result.h"
#include "roadfleet/roughness/iri.h"
#include "roadfleet/vehicle/reference_vehicles.h"

namespace roadfleet {
namespace {

VehicleCalibration half_car_estimate(const std::string& id, double ks1_scale) {
  VehicleCalibration c;
  c.vehicle_id = id;
  c.model = VehicleModel::half_car;
  HalfCarParameters p = kTable1HalfCar;
  p.Ks1_N_per_m *= ks1_scale;
  c.parameters.vehicle_id = id;
  c.parameters.parameters = p;
  c.objective = 1.0;
  return c;
}

double ks1(const CalibrationBook& b, const std::string& id) {
  return std::get<HalfCarParameters>(b.find(id)->parameters.parameters).Ks1_N_per_m;
}

TEST(SectionStatus, TextRoundTripsAndOnlySolvedOrFastPathHaveAProfile) {
  for (const auto s : {SectionStatus::solved, SectionStatus::fast_path, SectionStatus::insufficient_vehicles,
                       SectionStatus::inconsistent_passes, SectionStatus::no_data, SectionStatus::error}) {
    EXPECT_EQ(parse_section_status(to_string(s)), s) << to_string(s);
    SectionResult r;
    r.status = s;
    EXPECT_EQ(r.has_profile(), s == SectionStatus::solved || s == SectionStatus::fast_path) << to_string(s);
  }
  EXPECT_STREQ(to_string(SectionStatus::fast_path), "calibrated_fast_path");  // sections.csv keeps its values
  EXPECT_FALSE(parse_section_status("Solved").has_value());
}

TEST(CalibrationBook, RunningMeanIsGeometricMeanOfTheGroups) {
  CalibrationBook book(2, CalibrationMerge::running_mean);
  book.update(half_car_estimate("v", 1.0));
  EXPECT_FALSE(book.is_calibrated("v"));
  book.update(half_car_estimate("v", 4.0));
  EXPECT_TRUE(book.is_calibrated("v"));
  EXPECT_EQ(book.find("v")->n_sections, 2u);
  // Ks1/ms is a group: its geometric mean is sqrt(1 * 4) = 2 times Table 1's.
  EXPECT_NEAR(ks1(book, "v") / kTable1HalfCar.Ks1_N_per_m, 2.0, 1e-9);
  // The other groups are unchanged.
  const auto& p = std::get<HalfCarParameters>(book.find("v")->parameters.parameters);
  EXPECT_NEAR(p.Kt2_N_per_m / p.ms_kg, kTable1HalfCar.Kt2_N_per_m / kTable1HalfCar.ms_kg, 1e-6);
  EXPECT_NEAR(p.wheelbase_m(), kTable1HalfCar.wheelbase_m(), 1e-12);
}

TEST(CalibrationBook, LatestReplacesValuesButCountsSections) {
  CalibrationBook book(2, CalibrationMerge::latest);
  book.update(half_car_estimate("v", 1.0));
  EXPECT_FALSE(book.is_calibrated("v"));
  book.update(half_car_estimate("v", 4.0));
  EXPECT_EQ(book.find("v")->n_sections, 2u);
  EXPECT_TRUE(book.is_calibrated("v"));  // was never calibrated before: n_sections stuck at 1
  EXPECT_NEAR(ks1(book, "v") / kTable1HalfCar.Ks1_N_per_m, 4.0, 1e-9);
}

// An estimate whose section's search ended lower from its own start than from the book's
// entry (VehicleCalibration::replaces_entry) replaces the entry: not averaged, counted anew.
TEST(CalibrationBook, AnEstimateThatBeatTheEntryReplacesIt) {
  CalibrationBook book(2);
  book.update(half_car_estimate("v", 4.0));
  VehicleCalibration better = half_car_estimate("v", 1.0);
  better.replaces_entry = true;
  book.update(better);
  EXPECT_EQ(book.find("v")->n_sections, 1u);
  EXPECT_FALSE(book.is_calibrated("v"));
  EXPECT_FALSE(book.find("v")->replaces_entry);
  EXPECT_NEAR(ks1(book, "v") / kTable1HalfCar.Ks1_N_per_m, 1.0, 1e-9);
  book.update(half_car_estimate("v", 4.0));  // then merged as before
  EXPECT_TRUE(book.is_calibrated("v"));
  EXPECT_NEAR(ks1(book, "v") / kTable1HalfCar.Ks1_N_per_m, 2.0, 1e-9);
}

TEST(CalibrationBook, KnownVehiclesStayAndRestoreKeepsTheWeight) {
  CalibrationBook book(2);
  Vehicle known;
  known.vehicle_id = "k";
  known.parameters = kTable1HalfCar;
  book.add_known(known);
  book.update(half_car_estimate("k", 3.0));
  EXPECT_NEAR(ks1(book, "k"), kTable1HalfCar.Ks1_N_per_m, 1e-9);
  EXPECT_TRUE(book.is_calibrated("k"));

  // A restored entry of 3 sections weighs 3 against a new estimate.
  VehicleCalibration saved = half_car_estimate("v", 1.0);
  saved.n_sections = 3;
  book.set(saved);
  book.update(half_car_estimate("v", 16.0));
  EXPECT_EQ(book.find("v")->n_sections, 4u);
  EXPECT_NEAR(ks1(book, "v") / kTable1HalfCar.Ks1_N_per_m, std::pow(16.0, 0.25), 1e-9);

  // merge_calibrations returns the merged entries.
  const std::vector<VehicleCalibration> est{half_car_estimate("w", 2.0)};
  const auto merged = merge_calibrations(book, est);
  ASSERT_EQ(merged.size(), 1u);
  EXPECT_EQ(merged[0].n_sections, 1u);
}

PassSegment segment(const std::string& pass, const std::string& vehicle, VehicleModel model = VehicleModel::half_car) {
  PassSegment s;
  s.pass_id = pass;
  s.vehicle_id = vehicle;
  s.model = model;
  s.section_id = "R1/fwd/1";
  return s;
}

TEST(SectionEligibility, ConsensusFastPathAndReasons) {
  PipelineConfig config;  // 3 distinct vehicles, fast path from 3 passes
  CalibrationBook book(1);
  std::vector<PassSegment> segs{segment("a1", "a"), segment("b1", "b")};
  auto e = decide_section_eligibility(segs, book, config);
  EXPECT_EQ(e.path, SolvePath::not_enough);
  EXPECT_NE(e.reason.find("2 distinct vehicle(s), 3 needed"), std::string::npos) << e.reason;

  segs.push_back(segment("c1", "c"));
  e = decide_section_eligibility(segs, book, config);
  EXPECT_EQ(e.path, SolvePath::consensus);
  EXPECT_EQ(e.vehicle_ids, (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(e.n_calibrated, 0u);

  for (const char* id : {"a", "b", "c"}) book.update(half_car_estimate(id, 1.0));
  e = decide_section_eligibility(segs, book, config);
  EXPECT_EQ(e.path, SolvePath::fast_path);
  // Two calibrated vehicles, two passes: below min_fast_path_passes.
  segs.pop_back();
  e = decide_section_eligibility(segs, book, config);
  EXPECT_EQ(e.path, SolvePath::not_enough);
  EXPECT_NE(e.reason.find("2 pass(es) of calibrated vehicles, 3 needed"), std::string::npos) << e.reason;
  segs.push_back(segment("a2", "a"));
  EXPECT_EQ(decide_section_eligibility(segs, book, config).path, SolvePath::fast_path);
  config.fast_path = false;
  EXPECT_EQ(decide_section_eligibility(segs, book, config).path, SolvePath::not_enough);
}

TEST(SectionEligibility, MixedModelsKeepTheModelWithMoreVehicles) {
  PipelineConfig config;
  CalibrationBook book(1);
  std::vector<PassSegment> segs{segment("a", "a", VehicleModel::sprung_mass), segment("b", "b"),
                                segment("c", "c", VehicleModel::sprung_mass), segment("d", "d", VehicleModel::sprung_mass)};
  const auto e = decide_section_eligibility(segs, book, config);
  EXPECT_EQ(e.model, VehicleModel::sprung_mass);
  EXPECT_TRUE(e.mixed_models);
  EXPECT_EQ(e.n_passes, 3u);
  EXPECT_EQ(e.path, SolvePath::consensus);
}

// A random profile (band-limited noise) on a grid, and copies shifted by known offsets.
std::vector<double> random_profile(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1e-3);
  std::vector<double> w(n), out(n, 0.0);
  for (double& x : w) x = g(rng);
  for (std::size_t j = 0; j < n; ++j)  // 1 m moving average: wavelengths of metres
    for (std::size_t k = j; k < std::min(n, j + 20); ++k) out[j] += w[k] / 20;
  return out;
}

// Pass p sees road(x + d_p) on n points of spacing h, `road` starting at road_start_m.
std::vector<std::vector<double>> shifted_passes(const std::vector<double>& road, double road_start_m, double h,
                                                std::size_t n, const std::vector<double>& d) {
  std::vector<std::vector<double>> profiles;
  for (double dp : d) {
    std::vector<double> p(n);
    for (std::size_t j = 0; j < n; ++j) p[j] = interpolate_on_grid(road, road_start_m, h, static_cast<double>(j) * h + dp);
    profiles.push_back(p);
  }
  return profiles;
}

TEST(SectionAlignment, RecoversOffsetsAndTakesTheFleetMeanAsDatum) {
  const double h = 0.05;
  const std::size_t n = 3000;  // 150 m
  const std::vector<double> road = random_profile(n + 400, 7);
  // pass p sees road(x + d_p): its chainage x lags the truth by d_p, so its offset (subtracted
  // from its chainage) is -d_p, relative to the fleet's mean.
  const std::vector<double> d{0.4, -0.3, 0.8, 0.1, -0.6};
  const std::vector<std::vector<double>> profiles = shifted_passes(road, -10.0, h, n, d);
  AlignmentOptions o;
  o.windowed.window_m = 0;
  const SectionAlignment a = align_section(profiles, h, 0, o);
  double mean_d = 0;
  for (double dp : d) mean_d += dp / static_cast<double>(d.size());
  for (std::size_t p = 0; p < d.size(); ++p) {
    ASSERT_TRUE(a.passes[p].valid);
    EXPECT_NEAR(a.passes[p].offset_m, -(d[p] - mean_d), 0.01) << p;
    EXPECT_GT(a.passes[p].correlation, 0.99);
  }
  // Applying it: every pass's chainage moves by its offset relative to the datum.
  std::vector<FleetPassInput> inputs(d.size());
  for (auto& in : inputs) in.front_chainage_m = {10.0, 20.0};
  apply_section_alignment(a, 0.0, h, inputs);
  for (std::size_t p = 0; p < d.size(); ++p) EXPECT_NEAR(inputs[p].front_chainage_m[0], 10.0 - a.passes[p].offset_m, 1e-9);
}

TEST(SectionAlignment, RoundOnesReferenceIsThePassTheOthersAgreeWith) {
  // Three passes of two vehicles whose profiles are not the road's shape (the road plus a
  // stronger copy 6.5 m on), the longest of them first; five passes of the road itself.
  // (The registration this choice mends: section_registration_test.cpp.)
  const double h = 0.05;
  const std::size_t n = 3000;
  const std::vector<double> road = random_profile(n + 800, 11);
  const std::vector<double> d{0.4, -0.3, 0.8, 0.1, -0.6, 0.5, -0.2, 0.3};
  const std::vector<std::size_t> vehicle{0, 1, 1, 2, 3, 4, 5, 6};
  const std::vector<std::size_t> samples{900, 800, 800, 700, 700, 600, 600, 500};
  std::vector<std::vector<double>> profiles;
  for (std::size_t p = 0; p < d.size(); ++p) {
    std::vector<double> x(n);
    for (std::size_t j = 0; j < n; ++j) {
      const double at = static_cast<double>(j) * h + d[p];
      x[j] = interpolate_on_grid(road, -20.0, h, at) + (p < 3 ? 1.5 * interpolate_on_grid(road, -20.0, h, at + 6.5) : 0.0);
    }
    profiles.push_back(x);
  }
  AlignmentOptions o;
  o.windowed.window_m = 0;
  const std::vector<std::string> pass_id{"a", "c", "b", "e", "d", "f", "g", "h"};
  const std::vector<std::size_t> candidates = reference_candidates(samples, vehicle, pass_id, 4);
  // One pass per vehicle, longest first, equal lengths in pass_id order.
  EXPECT_EQ(candidates, (std::vector<std::size_t>{0, 2, 4, 3}));
  // The longest pass correlates with the road's passes less than they do with each other.
  const SectionAlignment chosen = align_section(profiles, h, candidates, o);
  EXPECT_GE(chosen.reference_pass, 3u);
  EXPECT_EQ(align_section(profiles, h, std::size_t{0}, o).reference_pass, 0u);
}

TEST(SectionAlignment, PassFartherThanTheWindowIsFoundInTheFarSearch) {
  // Five passes within a metre and one 14 m off (a GNSS error correlated over the pass):
  // beyond max_lag_m of the others, so the first search cannot find it.
  const double h = 0.05;
  const std::size_t n = 3000;
  const std::vector<double> road = random_profile(n + 800, 13);
  const std::vector<double> d{0.4, -0.3, 0.8, 0.1, -0.6, 14.0};
  const std::vector<std::vector<double>> profiles = shifted_passes(road, -20.0, h, n, d);
  AlignmentOptions o;
  o.windowed.window_m = 0;
  o.coarse_min_wavelength_m = 0;  // step 2b in one band
  o.far_max_lag_m = 0;
  double mean_d = 0;  // the datum: the mean of the five (the far pass is more than 2 m off)
  for (std::size_t p = 0; p < 5; ++p) mean_d += d[p] / 5;
  const double want = -(d[5] - mean_d);
  const SectionAlignment near = align_section(profiles, h, 0, o);
  EXPECT_GT(std::abs(near.passes[5].offset_m - want), 1.0);
  o.far_max_lag_m = 25.0;
  const SectionAlignment far = align_section(profiles, h, 0, o);
  ASSERT_TRUE(far.passes[5].valid);
  EXPECT_NEAR(far.passes[5].offset_m, want, 0.02);
  EXPECT_GT(far.passes[5].correlation, 0.99);
  // The others keep their offsets, now about a datum the far pass no longer pulls.
  for (std::size_t p = 0; p < 5; ++p) EXPECT_NEAR(far.passes[p].offset_m, -(d[p] - mean_d), 0.01) << p;
}

TEST(SectionAlignment, CoarseBandFirstKeepsAPassWhoseShortWavelengthsMisleadOnTheRoad) {
  // A pass inverted with parameters far from its vehicle's (held-out S710: a truck with the
  // nominal truck's parameters, 7 m off by its GNSS): its long wavelengths are still the
  // road's, its short ones are not. Here they are the road's 5 m nearer the others, three times as
  // strong, so in 1-30 m the pass correlates best 5 m from where it is (1 m from the others, no
  // outlier); in 8-60 m it does not.
  const double h = 0.05;
  const std::size_t n = 3000;
  const std::vector<double> fine = random_profile(n + 1200, 17);
  std::vector<double> coarse(n + 1200, 0.0);
  {
    const std::vector<double> w = random_profile(n + 1200, 19);
    for (std::size_t j = 0; j < coarse.size(); ++j)  // long wavelengths: a further 10 m moving average
      for (std::size_t k = j; k < std::min(coarse.size(), j + 200); ++k) coarse[j] += 0.5 * w[k] / 200 * std::sqrt(200.0);
  }
  const std::vector<double> d{0.4, -0.3, 0.8, 0.1, -0.6, 6.0};
  const std::vector<std::vector<double>> long_part = shifted_passes(coarse, -30.0, h, n, d);
  std::vector<double> d_short = d;
  d_short[5] -= 5.0;
  const std::vector<std::vector<double>> short_part = shifted_passes(fine, -30.0, h, n, d_short);
  std::vector<std::vector<double>> profiles(d.size(), std::vector<double>(n));
  for (std::size_t p = 0; p < d.size(); ++p)
    for (std::size_t j = 0; j < n; ++j) profiles[p][j] = long_part[p][j] + (p == 5 ? 3.0 : 1.0) * short_part[p][j];
  AlignmentOptions o;
  o.windowed.window_m = 0;
  double mean_d = 0;
  for (std::size_t p = 0; p < 5; ++p) mean_d += d[p] / 5;
  const double want = -(d[5] - mean_d);
  o.coarse_min_wavelength_m = 0;
  const SectionAlignment one_band = align_section(profiles, h, 0, o);
  EXPECT_GT(std::abs(one_band.passes[5].offset_m - want), 3.0) << one_band.passes[5].offset_m;
  o.coarse_min_wavelength_m = 8.0;
  const SectionAlignment two_bands = align_section(profiles, h, 0, o);
  ASSERT_TRUE(two_bands.passes[5].valid);
  EXPECT_NEAR(two_bands.passes[5].offset_m, want, 0.3);
  for (std::size_t p = 0; p < 5; ++p) EXPECT_NEAR(two_bands.passes[p].offset_m, -(d[p] - mean_d), 0.05) << p;
}

TEST(SectionReport, ProfileIriAndRoadEnd) {
  // A consensus of two identical sprung-mass passes carrying a 5 m sine on 0..140 m.
  const double h = 0.05;
  ConsensusResult cr;
  cr.model = VehicleModel::sprung_mass;
  const std::size_t G = 2801;
  cr.profiles.resize(G, 2);
  cr.spread_m.assign(G, 0.0);
  for (std::size_t g = 0; g < G; ++g) {
    const double x = static_cast<double>(g) * h;
    cr.grid_m.push_back(x);
    cr.profiles(static_cast<Eigen::Index>(g), 0) = cr.profiles(static_cast<Eigen::Index>(g), 1) =
        2e-3 * std::sin(2 * M_PI * x / 5.0);
  }
  PipelineConfig config;
  Section s{"R1/fwd/1", "R1", TravelDirection::forward, 1, 20.0, 120.0, 1000.0};
  SectionResult r;
  report_section(s, cr, config, r);
  ASSERT_EQ(r.chainage_m.size(), 2001u);
  EXPECT_NEAR(r.chainage_m.front(), 20.0, 1e-9);
  EXPECT_NEAR(r.chainage_m.back(), 120.0, 1e-9);
  EXPECT_EQ(r.pass_profiles_m.size(), 2u);
  std::vector<double> dist, elev;
  for (std::size_t j = 0; j < r.chainage_m.size(); ++j) dist.push_back(r.chainage_m[j] - 20.0), elev.push_back(r.elevation_m[j]);
  EXPECT_NEAR(r.iri_m_per_km, iri_m_per_km(dist, elev, config.iri), 1e-12);
  EXPECT_GT(r.iri_m_per_km, 0.5);
  // At a road end the report is clipped to what the grid covers...
  Section end{"R1/fwd/9", "R1", TravelDirection::forward, 9, 50.0, 150.0, 150.0};
  SectionResult re;
  report_section(end, cr, config, re);
  EXPECT_NEAR(re.reported_end_m(), 140.0, 1e-9);
  // ...and a section the grid does not cover is an error.
  Section far{"R1/fwd/2", "R1", TravelDirection::forward, 2, 100.0, 200.0, 1000.0};
  SectionResult rf;
  EXPECT_THROW(report_section(far, cr, config, rf), std::runtime_error);
}

}  // namespace
}  // namespace roadfleet
