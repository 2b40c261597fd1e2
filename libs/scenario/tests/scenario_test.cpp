#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "roadfleet/geo/map_matching.h"
#include "roadfleet/inverse/chainage_mapping.h"
#include "roadfleet/inverse/drift_removal.h"
#include "roadfleet/inverse/band_limit.h"
#include "roadfleet/inverse/invert_half_car.h"
#include "roadfleet/passfile/pass_csv.h"
#include "roadfleet/scenario/scenario.h"
#include "roadfleet/signal/band_pass.h"
#include "roadfleet/signal/resample.h"

namespace roadfleet {
namespace {

ScenarioConfig small_config() {
  ScenarioConfig c;
  c.road_length_m = 400;
  c.max_start_offset_m = 50;
  c.vehicles = 2;
  c.passes_per_vehicle = 1;
  c.sample_rate_hz = 500;
  return c;
}

TEST(Scenario, PassesLookLikeARecorder) {
  const Scenario s = simulate_scenario(small_config());
  ASSERT_EQ(s.passes.size(), 2u);
  for (const Pass& p : s.passes) {
    EXPECT_EQ(p.model, VehicleModel::half_car);
    EXPECT_EQ(p.accel_z_mps2.size(), p.t_s.size());
    EXPECT_EQ(p.pitch_rate_radps.size(), p.t_s.size());
    EXPECT_NEAR(p.sample_interval_s(), 0.002, 1e-12);
    // Already moving at the first sample: the body is not at rest.
    EXPECT_GT(std::abs(p.accel_z_mps2[0]) + std::abs(p.accel_z_mps2[1]), 0.0);
    EXPECT_GE(p.fixes.size(), 300 / 25u);
    std::stringstream csv;
    write_pass_csv(csv, p);
    const Pass back = parse_pass_csv(csv, "mem");
    EXPECT_EQ(back.accel_z_mps2, p.accel_z_mps2);
  }
  EXPECT_NE(s.vehicles[0].parameters.index(), std::variant_npos);
  EXPECT_NE(std::get<HalfCarParameters>(s.vehicles[0].parameters), std::get<HalfCarParameters>(s.vehicles[1].parameters));
}

TEST(Scenario, KnownVehicleInvertsToTheTrueProfile) {
  // End-to-end through map matching with the true parameters: the data are right.
  ScenarioConfig c = small_config();
  c.snr_power_ratio = INFINITY;
  const Scenario s = simulate_scenario(c);
  const Pass& pass = s.passes[0];
  const auto spans = match_pass(s.network.network, pass);
  ASSERT_EQ(spans.size(), 1u);
  const auto& span = spans[0];
  const auto& params = std::get<HalfCarParameters>(s.vehicles[0].parameters);
  const std::span<const double> a(pass.accel_z_mps2.data() + span.first_sample, span.sample_count());
  const std::span<const double> w(pass.pitch_rate_radps.data() + span.first_sample, span.sample_count());
  InverseOptions opt;
  opt.band_limit_cutoff_hz = band_limit_cutoff_hz(c.speed_max_mps, 0.3);
  const auto r = invert_half_car(params, a, w, pass.sample_interval_s(), opt);
  const double spacing = 0.05;
  const auto grid = uniform_grid(std::ceil(span.chainage_m.front()) + 20, spacing,
                                 static_cast<std::size_t>((span.chainage_m.back() - span.chainage_m.front() - 40) / spacing));
  const auto est = remove_drift(resample_on_chainage(span.chainage_m, r.axle1_m, grid), spacing);
  std::vector<double> truth;
  for (double x : grid) truth.push_back(s.true_profile.at(x));
  const double err = band_error(est, truth, spacing);
  const double corr = band_correlation(est, truth, spacing);
  std::printf("scenario pass, known vehicle, via map matching (%.2f m chainage residual): band error %.3f, correlation %.3f\n",
              span.residual_rms_m, err, corr);
  EXPECT_GT(corr, 0.9);
}

TEST(Scenario, ConfigErrorsNameTheKey) {
  const auto path = std::filesystem::temp_directory_path() / ("rf_scn_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << "scenario:\n  vehicles: 4\n  colour: red\n";
  try {
    load_scenario_config(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("colour"), std::string::npos);
  }
  std::ofstream(path) << "scenario:\n  vehicles: 4\n  road_class: Q\n";
  EXPECT_THROW(load_scenario_config(path), std::runtime_error);
  std::ofstream(path) << "scenario:\n  vehicles: 3\n  snr_power_ratio: inf\n  model: sprung_mass\n";
  const auto c = load_scenario_config(path);
  EXPECT_EQ(c.vehicles, 3u);
  EXPECT_TRUE(std::isinf(c.snr_power_ratio));
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace roadfleet
