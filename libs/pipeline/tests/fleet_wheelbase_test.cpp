// The wheelbase checked against the fleet's road (fleet_wheelbase.h) on a campaign of the
// exact state-space model (libs/campaign): seven half-cars of Table 1 +-30 % (wheelbases
// 3.3-6.2 m, unknown to the check, which inverts with Table 1), Gauss-Markov GNSS 2 m,
// SNR 100, speed varying within a pass.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "roadfleet/campaign/campaign.h"
#include "roadfleet/pipeline/fleet_wheelbase.h"
#include "roadfleet/pipeline/section_solver.h"

namespace roadfleet {
namespace {

CampaignSpec seven_vehicles() {
  CampaignSpec c;
  c.campaign_id = "FW1";
  c.seed = 7;
  c.family = FleetFamily::table1_spread30;
  c.vehicles = 7;
  c.passes_min = 2;
  c.passes_max = 3;
  c.road_length_m = 600;
  c.road_class = Iso8608Class::B;
  c.snr_power_ratio = 100;
  c.gnss.sigma_m = 2.0;
  c.gnss.tau_s = 20.0;
  c.gnss.rate_hz = 5.0;
  return c;
}

std::map<std::string, double> true_wheelbases(const Campaign& c) {
  std::map<std::string, double> out;
  for (const PassTruth& t : c.pass_truths) out[t.vehicle_id] = t.wheelbase_m;
  return out;
}

// Segments of every pass, each vehicle's rear axle placed with `wheelbase_m`.
std::map<std::string, std::vector<PassSegment>> segments(const Campaign& c, const PipelineConfig& config) {
  std::vector<PassSegment> all;
  for (const Pass& p : c.passes)
    for (auto& s : segment_pass(c.network.network, p, config)) all.push_back(std::move(s));
  return group_by_section(std::move(all));
}

TEST(FleetWheelbase, WrongWheelbasesComeBackFromTheFleetsRoad) {
  const Campaign c = generate_campaign(seven_vehicles());
  const std::map<std::string, double> truth = true_wheelbases(c);
  ASSERT_EQ(truth.size(), 7u);
  PipelineConfig config;
  config.estimated_wheelbase_m = truth;
  // Two vehicles placed far off, as the pass estimate's false peaks left them (S358: +53 %,
  // +112 %), one 12 % short.
  const std::map<std::string, double> misplaced{{"veh-02", 1.6}, {"veh-05", 1.5}, {"veh-06", 0.88}};
  for (const auto& [id, factor] : misplaced) config.estimated_wheelbase_m[id] *= factor;
  const auto corrections = fleet_wheelbase_corrections(c.network.network, segments(c, config), config);
  ASSERT_EQ(corrections.size(), 7u);
  for (const FleetWheelbaseCorrection& f : corrections) {
    const double L = truth.at(f.vehicle_id);
    const double corrected = f.wheelbase_m + f.correction_m;
    std::printf("%s: L %.2f m, placed %.2f m, fleet %.2f m (error %+.1f %%), %zu of %zu lags agree, %zu tried\n",
                f.vehicle_id.c_str(), L, f.wheelbase_m, corrected, 100 * (corrected - L) / L, f.lags_agreeing,
                f.lags_used, f.lags_tried);
    // Measured (seed 7): placed right, the fleet's figure errs by up to 4.3 % (the
    // nominal inverse's phase at the two axles of a vehicle 30 % off, fleet_wheelbase.h);
    // placed 12-60 % off, the first measurement comes back to within 6 %.
    EXPECT_LE(std::abs(corrected - L), (misplaced.count(f.vehicle_id) ? 0.10 : 0.05) * L) << f.vehicle_id;
  }

  // Corrected, cut again and confirmed as solve_offline does it: every vehicle within 10 %
  // (measured: 7.7 %, the vehicle placed 50 % long), the median within 3 % (measured 2.0 %).
  std::vector<std::string> notes;
  PendingWheelbaseCorrections pending;
  const std::set<std::string> corrected =
      correct_wheelbases_by_fleet(c.network.network, segments(c, config), config, pending, &notes);
  EXPECT_EQ(pending.size(), corrected.size());
  correct_wheelbases_by_fleet(c.network.network, segments(c, config), config, pending, &notes);
  for (const auto& n : notes) std::printf("%s\n", n.c_str());
  std::vector<double> errors;
  for (const auto& [id, L] : truth) {
    const double e = std::abs(config.estimated_wheelbase_m.at(id) - L) / L;
    std::printf("%s: %.2f m after the rounds (error %.1f %%)\n", id.c_str(), config.estimated_wheelbase_m.at(id), 100 * e);
    if (misplaced.count(id)) EXPECT_TRUE(corrected.count(id)) << id;
    EXPECT_LE(e, 0.10) << id;
    errors.push_back(e);
  }
  std::sort(errors.begin(), errors.end());
  EXPECT_LE(errors[errors.size() / 2], 0.03);
}

TEST(FleetWheelbase, GivenWheelbaseIsKeptAndReported) {
  const Campaign c = generate_campaign(seven_vehicles());
  PipelineConfig config;
  config.estimated_wheelbase_m = true_wheelbases(c);
  const double wrong = 1.5 * config.estimated_wheelbase_m.at("veh-03");
  config.wheelbase_m["veh-03"] = wrong;  // pipeline.yaml's: given
  std::vector<std::string> notes;
  PendingWheelbaseCorrections pending;
  const auto corrected = correct_wheelbases_by_fleet(c.network.network, segments(c, config), config, pending, &notes);
  EXPECT_EQ(corrected.count("veh-03"), 0u);
  bool reported = false;
  for (const auto& n : notes) reported |= n.find("vehicle veh-03") != std::string::npos && n.find("fleet") != std::string::npos;
  EXPECT_TRUE(reported);
}

}  // namespace
}  // namespace roadfleet

namespace roadfleet {
namespace {

// confirm_correction: the second measurement, at the corrected placement, keeps (and
// refines) or refutes the correction.
TEST(FleetWheelbase, ASecondMeasurementConfirmsOrPutsTheWheelbaseBack) {
  const WheelbaseEstimateOptions o;
  FleetWheelbaseCorrection at;
  at.vehicle_id = "veh-03";
  at.wheelbase_m = at.measured_at_m = 4.00;  // corrected from 4.26 m
  at.lags_used = at.lags_agreeing = 4;
  at.correction_m = 0.10;  // 2.5 %: confirmed, refined
  ConfirmedWheelbase k = confirm_correction(at, 4.26, o);
  EXPECT_TRUE(k.confirmed);
  EXPECT_DOUBLE_EQ(k.wheelbase_m, 4.10);
  at.correction_m = 0.02;  // 0.5 %: confirmed, below fleet_min_correction: kept as is
  k = confirm_correction(at, 4.26, o);
  EXPECT_TRUE(k.confirmed);
  EXPECT_DOUBLE_EQ(k.wheelbase_m, 4.00);
  at.correction_m = -1.98;  // S371's veh-03: on to 2.02 m, not confirmed
  k = confirm_correction(at, 4.26, o);
  EXPECT_FALSE(k.confirmed);
  EXPECT_DOUBLE_EQ(k.wheelbase_m, 4.26);
  at.correction_m = 0.0;
  at.lags_agreeing = 2;  // 2 of 4: the lags disagree
  k = confirm_correction(at, 4.26, o);
  EXPECT_FALSE(k.confirmed);
  EXPECT_DOUBLE_EQ(k.wheelbase_m, 4.26);
}

}  // namespace
}  // namespace roadfleet
