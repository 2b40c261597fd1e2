#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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
#include "roadfleet/signal/statistics.h"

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

TEST(Scenario, StartTimesRollOverToTheNextDay) {
  // Pass k starts 10 k minutes after 08:00: pass 96 is the next day's midnight (it was
  // "T24:00:00Z", which no parser takes, so fleets of more than 96 passes broke).
  ScenarioConfig c = small_config();
  c.road_length_m = 100;
  c.max_start_offset_m = 5;
  c.sample_rate_hz = 100;
  c.vehicles = 98;
  const Scenario s = simulate_scenario(c);
  ASSERT_EQ(s.passes.size(), 98u);
  EXPECT_EQ(s.passes[0].start_utc, c.start_utc_date + "T08:00:00Z");
  EXPECT_EQ(s.passes[95].start_utc, c.start_utc_date + "T23:50:00Z");
  EXPECT_EQ(s.passes[96].start_utc, "2026-12-02T00:00:00Z");
  EXPECT_EQ(s.passes[97].start_utc, "2026-12-02T00:10:00Z");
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
    EXPECT_EQ(std::string(e.what()).rfind(path.string() + ":3: scenario.colour: unknown key (expected road_id, road_length_m,", 0), 0u)
        << e.what();
  }
  std::ofstream(path) << "vehicles: 4\nseeds: 2\n";  // keys at the top level, no scenario: map
  try {
    load_scenario_config(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path.string() + ":2: seeds: unknown key (expected road_id,", 0), 0u) << e.what();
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

namespace roadfleet {
namespace {

// Map matching against the scenario's true chainage, on the default campaign (1 Hz fixes,
// 0.1 m/s speed error) with 3 m and with 0.3 m GPS: each pass's chainage error (its mean
// over the pass, and its wander about that mean), and the fleet's mean error every 100 m,
// the absolute datum the alignment's consensus can have.
struct ChainageErrors {
  double rms_pass_mean_m = 0, worst_wander_m = 0, worst_fleet_mean_m = 0;
};

ChainageErrors chainage_errors(double gps_error_m, const MapMatchingOptions& options = {}) {
  ScenarioConfig c;
  c.gps_error_m = gps_error_m;
  c.sample_rate_hz = 200;  // chainage only: the responses are not looked at
  const Scenario s = simulate_scenario(c);
  EXPECT_EQ(s.true_chainage_m.size(), s.passes.size());
  ChainageErrors out;
  const auto n_bins = static_cast<std::size_t>(c.road_length_m / 100.0);
  std::vector<double> bin_sum(n_bins, 0.0), bin_count(n_bins, 0.0);
  for (std::size_t p = 0; p < s.passes.size(); ++p) {
    const auto spans = match_pass(s.network.network, s.passes[p], options);
    EXPECT_EQ(spans.size(), 1u);
    if (spans.empty()) continue;
    const auto& span = spans[0];
    std::vector<double> err(span.sample_count());
    for (std::size_t i = 0; i < err.size(); ++i) {
      const double truth = s.true_chainage_m[p][span.first_sample + i];
      err[i] = span.chainage_m[i] - truth;
      const auto bin = static_cast<std::size_t>(std::max(truth, 0.0) / 100.0);
      if (bin < n_bins) bin_sum[bin] += err[i], bin_count[bin] += 1.0;
    }
    const double pass_mean = mean(err);
    for (double e : err) out.worst_wander_m = std::max(out.worst_wander_m, std::abs(e - pass_mean));
    out.rms_pass_mean_m += pass_mean * pass_mean / static_cast<double>(s.passes.size());
  }
  out.rms_pass_mean_m = std::sqrt(out.rms_pass_mean_m);
  std::printf("  GPS %.1f m, speed walk %s: RMS of the per-pass mean error %.2f m, worst wander %.2f m; fleet mean per 100 m:",
              gps_error_m, options.speed_error_mps > 0 ? "smoothed" : "not smoothed", out.rms_pass_mean_m,
              out.worst_wander_m);
  for (std::size_t b = 0; b < n_bins; ++b) {
    const double fleet_mean = bin_sum[b] / bin_count[b];
    std::printf(" %+.2f", fleet_mean);
    out.worst_fleet_mean_m = std::max(out.worst_fleet_mean_m, std::abs(fleet_mean));
  }
  std::printf("\n");
  return out;
}

TEST(Scenario, MapMatchedChainageErrorOfTheDefaultCampaign) {
  // Measured (seed 2026, 200 Hz): 3 m GPS: 0.33 m, wander 0.88 m, fleet mean within
  // 0.13 m; 0.3 m GPS: 0.03 m, wander 0.48 m, and 0.84 m without the smoother.
  const ChainageErrors coarse = chainage_errors(3.0);
  EXPECT_LT(coarse.rms_pass_mean_m, 0.8);  // ~3 m / sqrt(50 fixes), plus the speed walk
  EXPECT_LT(coarse.worst_wander_m, 1.5);
  EXPECT_LT(coarse.worst_fleet_mean_m, 0.3);
  const ChainageErrors fine = chainage_errors(0.3);
  EXPECT_LT(fine.rms_pass_mean_m, 0.1);
  EXPECT_LT(fine.worst_wander_m, 0.7);
  EXPECT_LT(fine.worst_fleet_mean_m, 0.1);
  MapMatchingOptions constant_offset;
  constant_offset.speed_error_mps = 0.0;
  EXPECT_GT(chainage_errors(0.3, constant_offset).worst_wander_m, 1.5 * fine.worst_wander_m);
}

}  // namespace
}  // namespace roadfleet
