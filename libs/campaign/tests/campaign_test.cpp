#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <unistd.h>

#include "roadfleet/campaign/campaign.h"
#include "roadfleet/campaign/campaign_matrix.h"
#include "roadfleet/campaign/fleet_family.h"
#include "roadfleet/campaign/gnss_error.h"
#include "roadfleet/campaign/speed_history.h"
#include "roadfleet/passfile/pass_csv.h"
#include "roadfleet/vehicle/vehicle_yaml.h"

namespace roadfleet {
namespace {

namespace fs = std::filesystem;

CampaignSpec small_spec() {
  CampaignSpec c;
  c.campaign_id = "T1";
  c.seed = 17;
  c.road_length_m = 300;
  c.vehicles = 3;
  c.passes_min = 1;
  c.passes_max = 2;
  c.sample_rate_hz = 500;
  c.gnss = {GnssErrorKind::gauss_markov, 2.0, 20.0, 5.0, 0.05};
  return c;
}

TEST(GnssError, GaussMarkovHasItsSigmaAndCorrelationTime) {
  // sigma 3 m, tau 20 s at 1 Hz: lag-20 correlation e^-1, lag-1 exp(-1/20).
  std::mt19937_64 rng(5);
  const std::size_t n = 200000;
  const auto e = gnss_error_series(n, GnssErrorKind::gauss_markov, 3.0, 20.0, 1.0, rng);
  double m = 0, v = 0;
  for (double x : e) m += x;
  m /= n;
  for (double x : e) v += (x - m) * (x - m);
  v /= n;
  EXPECT_NEAR(std::sqrt(v), 3.0, 0.1);
  const auto corr = [&](std::size_t lag) {
    double s = 0;
    for (std::size_t i = 0; i + lag < n; ++i) s += (e[i] - m) * (e[i + lag] - m);
    return s / static_cast<double>(n - lag) / v;
  };
  EXPECT_NEAR(corr(20), std::exp(-1.0), 0.04);
  EXPECT_NEAR(corr(1), std::exp(-1.0 / 20.0), 0.01);
  // White: no correlation at lag 1.
  const auto w = gnss_error_series(n, GnssErrorKind::white, 3.0, 20.0, 1.0, rng);
  double s = 0, ww = 0;
  for (std::size_t i = 0; i + 1 < n; ++i) s += w[i] * w[i + 1];
  for (double x : w) ww += x * x;
  EXPECT_LT(std::abs(s / ww), 0.01);
  EXPECT_NEAR(std::sqrt(ww / n), 3.0, 0.03);
}

TEST(SpeedHistory, StaysInItsBandForEveryMode) {
  std::mt19937_64 rng(9);
  for (SpeedMode mode : {SpeedMode::constant, SpeedMode::varying, SpeedMode::stop_and_go}) {
    const SpeedHistory h(mode, 5.0, 25.0, rng);
    double lo = 1e9, hi = -1e9;
    for (double t = 0; t < 300; t += 0.01) {
      lo = std::min(lo, h.at(t));
      hi = std::max(hi, h.at(t));
    }
    EXPECT_GE(lo, 5.0 - 1e-9) << to_string(mode);
    EXPECT_LE(hi, 25.0 + 1e-9) << to_string(mode);
    if (mode == SpeedMode::constant) EXPECT_EQ(lo, hi);
    else EXPECT_GT(hi - lo, 10.0) << to_string(mode);  // spans most of the band
    if (mode == SpeedMode::stop_and_go) {
      EXPECT_LT(lo, 5.0 + 0.3 * 20 + 1e-9);
      EXPECT_GT(hi, 5.0 + 0.6 * 20 - 1e-9);
      // Half-cosine ramps: |dv/dt| <= 2 m/s^2 (the largest peak acceleration drawn).
      double worst = 0;
      for (double t = 0; t < 300; t += 0.01) worst = std::max(worst, std::abs(h.at(t + 0.01) - h.at(t)) / 0.01);
      EXPECT_LE(worst, 2.0 + 1e-3);
    }
  }
}

TEST(FleetFamily, EveryFamilyDrawsValidVehiclesInItsRanges) {
  std::mt19937_64 rng(3);
  const auto t4 = draw_fleet(FleetFamily::paper_table4, 8, rng);
  ASSERT_EQ(t4.size(), 8u);
  EXPECT_EQ(std::get<HalfCarParameters>(t4[0].parameters), paper_table4_fleet()[0]);
  EXPECT_EQ(std::get<HalfCarParameters>(t4[5].parameters).ms_kg, 17885);
  EXPECT_NE(std::get<HalfCarParameters>(t4[6].parameters), paper_table4_fleet()[0]);
  const auto mixed = draw_fleet(FleetFamily::mixed, 200, rng);
  for (const auto& v : mixed) {
    const auto& p = std::get<HalfCarParameters>(v.parameters);
    EXPECT_GE(p.wheelbase_m(), 2.5 - 1e-9) << v.vehicle_id;
    EXPECT_LE(p.wheelbase_m(), 7.0 + 1e-9) << v.vehicle_id;
    if (v.vehicle_id.starts_with("car")) EXPECT_LE(p.ms_kg, 1800);
    if (v.vehicle_id.starts_with("bus")) EXPECT_GE(p.ms_kg, 10000);
    // Body frequency of the front axle's share within the type's range (1.0-1.8 Hz overall).
    const double f1 = std::sqrt(p.Ks1_N_per_m / (p.ms_kg * p.D2_m / p.wheelbase_m())) / (2 * std::numbers::pi);
    EXPECT_GE(f1, 1.0 - 1e-9);
    EXPECT_LE(f1, 1.8 + 1e-9);
  }
  for (const char* kind : {"car", "van", "bus", "truck"})
    EXPECT_TRUE(std::any_of(mixed.begin(), mixed.end(), [&](const Vehicle& v) { return v.vehicle_id.starts_with(kind); }))
        << kind;
  const auto sm = draw_fleet(FleetFamily::sprung_mass, 3, rng);
  EXPECT_EQ(sm[0].model(), VehicleModel::sprung_mass);
}

TEST(Campaign, SameSeedSameCampaignOtherSeedOther) {
  const Campaign a = generate_campaign(small_spec());
  const Campaign b = generate_campaign(small_spec());
  ASSERT_EQ(a.passes.size(), b.passes.size());
  ASSERT_GE(a.passes.size(), 3u);
  for (std::size_t i = 0; i < a.passes.size(); ++i) {
    EXPECT_EQ(a.passes[i].accel_z_mps2, b.passes[i].accel_z_mps2);
    ASSERT_EQ(a.passes[i].fixes.size(), b.passes[i].fixes.size());
    EXPECT_EQ(a.passes[i].fixes.back().lat_deg, b.passes[i].fixes.back().lat_deg);
  }
  CampaignSpec other = small_spec();
  other.seed = 18;
  const Campaign c = generate_campaign(other);
  EXPECT_NE(a.truths[0].profile.elevation_m, c.truths[0].profile.elevation_m);
  // Draws: the same seed gives the same spec.
  CampaignMatrixSpec m;
  m.families = {{FleetFamily::mixed, 1}, {FleetFamily::paper_table4, 1}};
  m.speed_modes = {{SpeedMode::stop_and_go, 1}, {SpeedMode::constant, 1}};
  for (std::uint64_t s = 1; s < 40; ++s) {
    const CampaignSpec x = draw_campaign(m, s), y = draw_campaign(m, s);
    EXPECT_EQ(x.family, y.family);
    EXPECT_EQ(x.road_length_m, y.road_length_m);
    EXPECT_EQ(x.gnss.sigma_m, y.gnss.sigma_m);
    EXPECT_GE(x.vehicles, 3u);
    EXPECT_LE(x.vehicles, 30u);
    EXPECT_GE(x.road_length_m, 400);
    EXPECT_LE(x.road_length_m, 800);
    EXPECT_EQ(std::fmod(x.road_length_m, 100.0), 0.0);
    EXPECT_GE(x.gnss.sigma_m, 0.5);
    EXPECT_LE(x.gnss.sigma_m, 5.0);
    EXPECT_GE(x.speed_min_mps, 5.0 - 1e-9);
    EXPECT_LE(x.speed_max_mps, 25.0 + 1e-9);
  }
}

TEST(Campaign, PassesMatchTheirSpec) {
  CampaignSpec spec = small_spec();
  spec.speed_mode = SpeedMode::stop_and_go;
  spec.speed_min_mps = 5;
  spec.speed_max_mps = 25;
  spec.reverse_probability = 0.5;
  spec.vehicles = 6;
  const Campaign c = generate_campaign(spec);
  bool fwd = false, rev = false;
  for (std::size_t i = 0; i < c.passes.size(); ++i) {
    const Pass& p = c.passes[i];
    const PassTruth& t = c.pass_truths[i];
    EXPECT_NEAR(p.sample_interval_s(), 1.0 / 500, 1e-12);
    // GNSS at 5 Hz: a fix every 100 samples.
    ASSERT_GE(p.fixes.size(), 2u);
    EXPECT_EQ(p.fixes[1].sample_index - p.fixes[0].sample_index, 100u);
    for (const auto& f : p.fixes) {
      EXPECT_GE(f.speed_mps, 5.0 - 0.3);
      EXPECT_LE(f.speed_mps, 25.0 + 0.3);
    }
    ASSERT_EQ(t.route_chainage_m.size(), p.size());
    (t.direction == TravelDirection::forward ? fwd : rev) = true;
    const double travel = t.route_chainage_m.back() - t.route_chainage_m.front();
    EXPECT_EQ(travel > 0, t.direction == TravelDirection::forward);
    EXPECT_GT(std::abs(travel), 0.3 * 300);
  }
  EXPECT_TRUE(fwd);
  EXPECT_TRUE(rev);
}

TEST(Campaign, WrittenFilesReadBackAndTruthIsComplete) {
  CampaignSpec spec = small_spec();
  spec.network = true;
  spec.family = FleetFamily::mixed;
  spec.vehicles = 4;
  const Campaign c = generate_campaign(spec);
  ASSERT_EQ(c.network.network.roads().size(), 3u);
  EXPECT_EQ(c.undriven_roads, std::vector<std::string>{"R3"});
  // R2 starts where R1 ends: the route's truth is continuous across the junction.
  const LaneTruth* r1 = c.truth("R1", TravelDirection::forward);
  const LaneTruth* r2 = c.truth("R2", TravelDirection::forward);
  ASSERT_TRUE(r1 && r2);
  const double l1 = c.network.network.find("R1")->length_m();
  EXPECT_NEAR(r1->profile.at(l1 + 5.0), r2->profile.at(5.0), 1e-12);

  const fs::path dir = fs::temp_directory_path() / ("rf_campaign_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  write_campaign(dir, c);
  std::vector<PassFileError> errors;
  const auto passes = read_pass_directory(dir / "passes", &errors);
  EXPECT_TRUE(errors.empty());
  ASSERT_EQ(passes.size(), c.passes.size());
  for (const Pass& p : passes) {
    const auto it = std::find_if(c.passes.begin(), c.passes.end(), [&](const Pass& q) { return q.pass_id() == p.pass_id(); });
    ASSERT_NE(it, c.passes.end());
    EXPECT_EQ(p.accel_z_mps2, it->accel_z_mps2);  // round-trips exactly
    EXPECT_EQ(p.fixes.size(), it->fixes.size());
  }
  const auto vehicles = load_vehicles(dir / "truth" / "vehicles.yaml");
  ASSERT_EQ(vehicles.size(), 4u);
  EXPECT_EQ(std::get<HalfCarParameters>(vehicles[0].parameters).D1_m,
            std::get<HalfCarParameters>(c.vehicles[0].parameters).D1_m);
  for (const char* road : {"R1", "R2", "R3"})
    for (const char* d : {"fwd", "rev"})
      EXPECT_TRUE(fs::exists(dir / "truth" / (std::string("profile_") + road + "_" + d + ".csv"))) << road << d;
  EXPECT_TRUE(fs::exists(dir / "truth" / "campaign.yaml"));
  EXPECT_TRUE(fs::exists(dir / "roads.geojson"));
  fs::remove_all(dir);
}

TEST(Campaign, ExpectedSectionsNeedThreeVehiclesOverBothAxles) {
  CampaignSpec spec = small_spec();
  spec.vehicles = 5;
  spec.passes_min = spec.passes_max = 2;
  spec.reverse_probability = 0.0;
  spec.start_spread_m = 30;
  spec.start_fraction_max = 0.0;  // every pass records from before the road's start ...
  spec.end_spread_m = 30;
  spec.end_fraction_min = 1.0;    // ... to beyond its end (U(-30, 0) m short of it)
  const Campaign c = generate_campaign(spec);
  const auto e = expected_sections(c, 3);
  std::vector<std::string> ids;
  for (const auto& s : e) ids.push_back(s.section_id);
  EXPECT_EQ(ids, (std::vector<std::string>{"R1/fwd/0", "R1/fwd/1", "R1/fwd/2"}));
  for (const auto& s : e) EXPECT_EQ(s.vehicles, 5u);
  EXPECT_TRUE(expected_sections(c, 6).empty());
}

TEST(CampaignMatrix, ProjectConfigLoadsWithDisjointSeeds) {
  const auto m = load_campaign_matrix(fs::path(ROADFLEET_SOURCE_DIR) / "config/studies/campaign_matrix.yaml");
  EXPECT_GE(m.tuning_seeds.size(), 3u);
  EXPECT_GE(m.heldout_seeds.size(), 30u);
  for (auto s : m.heldout_seeds) EXPECT_EQ(std::count(m.tuning_seeds.begin(), m.tuning_seeds.end(), s), 0);
  const fs::path bad = fs::temp_directory_path() / ("rf_matrix_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(bad) << "campaign_matrix:\n  tuning_seeds: [1-3]\n  heldout_seeds: [3]\n";
  EXPECT_THROW(load_campaign_matrix(bad), std::runtime_error);
  std::ofstream(bad) << "campaign_matrix:\n  vehicle: [3, 4]\n";
  try {
    load_campaign_matrix(bad);
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(bad.string() + ":2: campaign_matrix.vehicle: unknown key (expected families, vehicles,", 0), 0u)
        << e.what();
  }
  fs::remove(bad);
}

}  // namespace
}  // namespace roadfleet
