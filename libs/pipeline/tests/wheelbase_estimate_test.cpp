// Wheelbase from the data (wheelbase_estimate.h) on campaigns of the exact state-space
// model (libs/scenario): half-cars with every parameter but the geometry drawn +-15 %
// around Table 1 (unknown to the estimate, which inverts with Table 1), GPS 3 m at 1 Hz,
// speeds 12-25 m/s, 500 m road of ISO class B, 1 kHz.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "roadfleet/pipeline/wheelbase_estimate.h"
#include "roadfleet/scenario/scenario.h"
#include "roadfleet/signal/statistics.h"

namespace roadfleet {
namespace {

ScenarioConfig campaign(double wheelbase_m, double snr, std::uint64_t seed) {
  ScenarioConfig sc;
  sc.road_length_m = 500;
  sc.turn_deg = 30;
  sc.max_start_offset_m = 20;
  sc.vehicles = 3;
  sc.passes_per_vehicle = 2;
  sc.parameter_spread = 0.15;
  sc.wheelbase_m = wheelbase_m;
  sc.snr_power_ratio = snr;
  sc.seed = seed;
  return sc;
}

struct CaseResult {
  double worst_pass_error = 0, worst_vehicle_error = 0, min_correlation = 1;
};

CaseResult run_case(double wheelbase_m, double snr, std::uint64_t seed) {
  const Scenario s = simulate_scenario(campaign(wheelbase_m, snr, seed));
  CaseResult r;
  for (const Pass& p : s.passes) {
    const WheelbaseEstimate e = estimate_pass_wheelbase(p);
    EXPECT_TRUE(e.valid) << p.pass_id() << ": " << e.reason;
    const double err = std::abs(e.wheelbase_m - wheelbase_m) / wheelbase_m;
    r.worst_pass_error = std::max(r.worst_pass_error, err);
    r.min_correlation = std::min(r.min_correlation, e.correlation);
    std::printf("  L %.2f SNR %5.0f %s: %.3f m (err %.2f %%) corr %.3f, %zu windows spread %.3f m\n", wheelbase_m, snr,
                p.pass_id().c_str(), e.wheelbase_m, 100 * err, e.correlation, e.windows, e.window_spread_m);
  }
  for (const auto& v : estimate_vehicle_wheelbases(s.passes)) {
    EXPECT_EQ(v.passes_used, 2u) << v.vehicle_id;
    const double err = std::abs(v.wheelbase_m - wheelbase_m) / wheelbase_m;
    r.worst_vehicle_error = std::max(r.worst_vehicle_error, err);
  }
  std::printf("L %.2f m SNR %.0f: worst pass error %.2f %%, worst vehicle (median of 2) %.2f %%, min corr %.3f\n",
              wheelbase_m, snr, 100 * r.worst_pass_error, 100 * r.worst_vehicle_error, r.min_correlation);
  return r;
}

// Measured (seeds 31 / 32, worst of 6 passes; worst vehicle = median of its 2 passes):
//   SNR 100: L 2.5 m 3.0 % (vehicle 2.3 %), 4.75 m 1.7 % (1.4 %), 7 m 1.3 % (1.0 %)
//   SNR 10:  L 2.5 m 3.9 % (vehicle 2.8 %), 4.75 m 2.4 % (1.8 %), 7 m 1.7 % (1.2 %)
// peak correlation >= 0.93 at SNR 100, >= 0.74 at SNR 10. The 2 % target at SNR 100
// holds from 4.75 m up; at 2.5 m the parameter errors' mixing of the axles
// (wheelbase_estimate.h) leaves up to 3 % (7.5 cm).
TEST(WheelbaseEstimate, ExactModelSnr100) {
  for (double L : {2.5, 4.75, 7.0}) {
    const CaseResult r = run_case(L, 100.0, 31);
    EXPECT_LE(r.worst_pass_error, L < 3 ? 0.035 : 0.02) << L;
    EXPECT_LE(r.worst_vehicle_error, L < 3 ? 0.03 : 0.02) << L;
    EXPECT_GE(r.min_correlation, 0.9) << L;
  }
}

TEST(WheelbaseEstimate, ExactModelSnr10) {
  for (double L : {2.5, 4.75, 7.0}) {
    const CaseResult r = run_case(L, 10.0, 32);
    EXPECT_LE(r.worst_pass_error, 0.05) << L;
    EXPECT_LE(r.worst_vehicle_error, 0.04) << L;
    EXPECT_GE(r.min_correlation, 0.7) << L;
  }
}

TEST(WheelbaseEstimate, InvalidInputsSayWhy) {
  Pass sm;
  sm.vehicle_id = "v";
  sm.model = VehicleModel::sprung_mass;
  EXPECT_FALSE(estimate_pass_wheelbase(sm).valid);
  EXPECT_NE(estimate_pass_wheelbase(sm).reason.find("half-car"), std::string::npos);
  // 20 m of travel: too short.
  std::vector<double> a(2000, 0.0), q(2000, 0.0), d(2000);
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = 0.01 * static_cast<double>(i);
  const WheelbaseEstimate e = estimate_wheelbase(a, q, 0.001, d);
  EXPECT_FALSE(e.valid);
  EXPECT_NE(e.reason.find("too short"), std::string::npos) << e.reason;
  EXPECT_TRUE(std::isnan(e.wheelbase_m));
}

}  // namespace
}  // namespace roadfleet
