// Fleet consensus on data from the exact (state-space) model of the paper's fleets,
// read from config/paper/keenahan2019.yaml (Table 2, Table 4).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "roadfleet/consensus/consensus.h"
#include "roadfleet/consensus/fleet_simulation.h"
#include "roadfleet/inverse/chainage_mapping.h"
#include "roadfleet/inverse/drift_removal.h"
#include "roadfleet/inverse/invert_half_car.h"
#include "roadfleet/paper/keenahan2019.h"
#include "roadfleet/signal/band_pass.h"
#include "roadfleet/vehicle/plausible_half_car.h"

namespace roadfleet {
namespace {

const Keenahan2019& paper() {
  static const Keenahan2019 p = load_keenahan2019(std::string(ROADFLEET_SHARED_DIR) + "/config/paper/keenahan2019.yaml");
  return p;
}
std::vector<SprungMassParameters> table2() { return paper().table2.vehicles; }
std::vector<HalfCarParameters> table4() { return paper().table4.vehicles; }  // D1 = D2 = Table 1's 2.375 m
HalfCarParameters table4_initial() { return paper().table4.initial_values; }

struct Fleet {
  RoadProfile road;
  FleetData data;
};

Fleet sprung_fleet(const std::vector<SprungMassParameters>& vehicles, double recorded_m = 100.0) {
  Fleet f{testing::paper_road(7), {}};
  std::vector<FleetPassInput> passes;
  for (std::size_t v = 0; v < vehicles.size(); ++v) {
    testing::PassSimulation s;
    s.recorded_m = recorded_m;
    s.speed_mps = 20.0 + static_cast<double>(v % 3);  // 20-22 m/s
    passes.push_back(testing::simulate_pass(f.road, "veh-" + std::to_string(v), nullptr, &vehicles[v], s));
  }
  f.data = prepare_fleet_data(passes);
  return f;
}

Fleet half_car_fleet(const std::vector<HalfCarParameters>& vehicles, double recorded_m = 100.0) {
  Fleet f{testing::paper_road(8), {}};
  std::vector<FleetPassInput> passes;
  for (std::size_t v = 0; v < vehicles.size(); ++v) {
    testing::PassSimulation s;
    s.recorded_m = recorded_m;
    s.speed_mps = 20.0 + static_cast<double>(v % 3);
    passes.push_back(testing::simulate_pass(f.road, "veh-" + std::to_string(v), &vehicles[v], nullptr, s));
  }
  FleetDataOptions o;
  f.data = prepare_fleet_data(passes, o);
  return f;
}

double consensus_band_error(const Fleet& f, const ConsensusResult& r) {
  const auto truth = remove_drift(testing::truth_on_grid(f.road, f.data), f.data.spacing_m);
  return band_error(r.consensus_m, truth, f.data.spacing_m);
}

TEST(FleetData, BatchedKernelMatchesScalarInverse) {
  const auto v = table4();
  const Fleet f = half_car_fleet({v[0], v[1]}, 40.0);
  const FleetObjective obj(f.data);
  const Eigen::MatrixXd R = obj.profiles(std::vector<HalfCarParameters>{v[0], v[1]});
  const auto grid = f.data.grid_m();
  double worst = 0;
  for (std::size_t pi = 0; pi < 2; ++pi) {
    const auto& p = f.data.passes[pi];
    std::vector<double> r1(p.body.x_m.size()), r2(p.body.x_m.size());
    axle_profile(p.body, front_axle_coefficients(v[pi]), f.data.newmark, r1);
    axle_profile(p.body, rear_axle_coefficients(v[pi]), f.data.newmark, r2);
    const auto g1 = resample_on_chainage(p.front_chainage_m, r1, grid);
    const auto g2 = resample_on_chainage(p.rear_chainage_m, r2, grid);
    for (std::size_t j = 0; j < grid.size(); ++j)
      worst = std::max({worst, std::abs(g1[j] - R(j, 2 * pi)), std::abs(g2[j] - R(j, 2 * pi + 1))});
  }
  std::printf("batched kernel vs axle_profile + resample_on_chainage: max |diff| %.2e m\n", worst);
  EXPECT_LE(worst, 1e-12);
}

TEST(FleetData, RealignedIsPreparedAgainBitForBit) {
  // The section's alignment moves each pass's chainage; its signals stay.
  const auto v = table4();
  const RoadProfile road = testing::paper_road(8);
  std::vector<FleetPassInput> passes;
  for (std::size_t k = 0; k < 3; ++k) {
    testing::PassSimulation s;
    s.recorded_m = 60.0;
    s.speed_mps = 20.0 + static_cast<double>(k);
    passes.push_back(testing::simulate_pass(road, "veh-" + std::to_string(k), &v[k], nullptr, s));
  }
  FleetDataOptions o;
  o.inverse.band_limit_cutoff_hz = 30.0;
  const FleetData before = prepare_fleet_data(passes, o);
  for (std::size_t k = 0; k < passes.size(); ++k)
    for (double& c : passes[k].front_chainage_m) c += 0.37 * static_cast<double>(k) - 0.2;
  const FleetData again = prepare_fleet_data(passes, o), realigned = realigned_fleet_data(before, passes, o);
  EXPECT_EQ(realigned.grid_start_m, again.grid_start_m);
  EXPECT_EQ(realigned.grid_size, again.grid_size);
  const FleetObjective a(again), r(realigned);
  const std::vector<HalfCarParameters> params(v.begin(), v.begin() + 3);
  EXPECT_TRUE(a.profiles(params) == r.profiles(params));
  EXPECT_THROW(realigned_fleet_data(before, std::span(passes).first(2), o), std::invalid_argument);
}

TEST(FleetObjective, DeterministicAcrossThreadsAndBatches) {
  const auto v = table4();
  const Fleet f = half_car_fleet({v[0], v[1], v[2]}, 30.0);
  std::vector<HalfCarParameters> trials;
  for (int t = 0; t < 19; ++t)
    for (int k = 0; k < 3; ++k) {
      auto p = v[static_cast<std::size_t>(k)];
      p.Ks1_N_per_m *= 1.0 + 0.01 * t;
      trials.push_back(p);
    }
  std::vector<double> c1(19), c2(19);
  FleetObjectiveOptions o1, o2;
  o2.threads = 2;
  FleetObjective(f.data, o1).evaluate(trials, c1);
  FleetObjective(f.data, o2).evaluate(trials, c2);
  for (int t = 0; t < 19; ++t) {
    EXPECT_EQ(c1[t], c2[t]);
    const double single = FleetObjective(f.data)(std::span<const HalfCarParameters>(trials.data() + 3 * t, 3));
    EXPECT_EQ(single, c1[t]);
  }
}

TEST(FleetObjective, ScaleInvarianceAndMinimumAtTruth) {
  const auto v = table4();
  const std::vector<HalfCarParameters> truth{v[0], v[1], v[2]};
  const Fleet f = half_car_fleet(truth, 60.0);
  const FleetObjective obj(f.data);
  const double j0 = obj(truth);
  auto scaled = truth;
  const double s[3] = {0.37, 2.9, 1.0 / 3.0};
  for (int k = 0; k < 3; ++k) {
    auto& p = scaled[static_cast<std::size_t>(k)];
    for (double* x : {&p.ms_kg, &p.Is_kgm2, &p.mu1_kg, &p.mu2_kg, &p.Ks1_N_per_m, &p.Ks2_N_per_m, &p.Cs1_Ns_per_m,
                      &p.Cs2_Ns_per_m, &p.Kt1_N_per_m, &p.Kt2_N_per_m})
      *x *= s[k];
  }
  const double j_scaled = obj(scaled);
  auto off = truth;
  off[1].Ks1_N_per_m *= 1.2;
  const double j_off = obj(off);
  auto initial = std::vector<HalfCarParameters>(3, table4_initial());
  const double j_init = obj(initial);
  std::printf("half-car J: truth %.3e, each vehicle scaled %.3e (rel diff %.1e), Ks1 of one +20%% %.3e, Table 4 "
              "initial %.3e\n",
              j0, j_scaled, std::abs(j_scaled - j0) / j0, j_off, j_init);
  EXPECT_LE(std::abs(j_scaled - j0), 1e-9 * j0);
  EXPECT_LE(j0, 1e-3);
  EXPECT_GT(j_off, 10 * j0);
  EXPECT_GT(j_init, 100 * j0);
  // Shrinking every profile cannot lower the normalised objective.
  const Eigen::MatrixXd R = obj.profiles(off);
  EXPECT_NEAR(obj.cost_of_profiles(0.01 * R), obj.cost_of_profiles(R), 1e-12);
}

TEST(SprungMassConsensus, Table2LeastSquaresExact) {
  const auto vehicles = table2();
  const Fleet f = sprung_fleet(vehicles);
  const ConsensusResult r = solve_consensus(f.data);
  double worst = 0;
  for (std::size_t v = 0; v < vehicles.size(); ++v) {
    const double e = r.m_over_k_s2[v] / vehicles[v].m_over_k_s2() - 1.0;
    std::printf("  vehicle %zu: m/k found %.6f true %.6f error %+.3f %%\n", v, r.m_over_k_s2[v],
                vehicles[v].m_over_k_s2(), 100 * e);
    worst = std::max(worst, std::abs(e));
  }
  const double be = consensus_band_error(f, r);
  std::printf("Table 2 fleet, least squares: worst m/k error %.3f %%, J %.2e, band error %.4f, rank %d\n", 100 * worst,
              r.objective, be, r.design_rank);
  EXPECT_EQ(r.design_rank, 6);
  EXPECT_LE(worst, 0.01);
  EXPECT_LE(be, 0.05);
}

TEST(SprungMassConsensus, Table2PaperCrossEntropyReducedBudget) {
  const auto vehicles = table2();
  const Fleet f = sprung_fleet(vehicles, 60.0);
  ConsensusOptions o;
  o.mode = ConsensusMode::PaperCrossEntropy;
  o.sprung_initial = paper().table2.initial_mean;
  o.cross_entropy.elite_fraction = paper().cross_entropy_elite_fraction;
  o.cross_entropy.population = 200;
  o.cross_entropy.max_generations = 150;
  o.cross_entropy.max_injections = 3;
  o.cross_entropy.std_tolerance = 1e-3;
  o.cross_entropy.seed = 3;
  const ConsensusResult r = solve_consensus(f.data, o);
  double worst = 0;
  for (std::size_t v = 0; v < vehicles.size(); ++v)
    worst = std::max(worst, std::abs(r.m_over_k_s2[v] / vehicles[v].m_over_k_s2() - 1.0));
  std::printf("Table 2 fleet, paper CE (pop 200): worst m/k error %.2f %%, J %.2e, %d generations, %lld evaluations, "
              "band error %.4f (%s)\n",
              100 * worst, r.objective, r.generations, r.evaluations, consensus_band_error(f, r),
              r.stop_reason.c_str());
  EXPECT_LE(worst, 0.05);
}

TEST(HalfCarConsensus, Table4ImprovedThreeVehicles) {
  const auto v = table4();
  const std::vector<HalfCarParameters> truth{v[0], v[1], v[2]};
  const Fleet f = half_car_fleet(truth);
  ConsensusOptions o;
  o.half_car_initial = table4_initial();
  const ConsensusResult r = solve_consensus(f.data, o);
  const double be = consensus_band_error(f, r);
  std::printf("Table 4 (3 vehicles) improved: J %.3e, band error %.4f, %d LM iterations, %lld evaluations (%s)\n",
              r.objective, be, r.refine_iterations, r.evaluations, r.stop_reason.c_str());
  for (std::size_t k = 0; k < 3; ++k) {
    const auto g = half_car_groups(r.half_car[k]), t = half_car_groups(truth[k]);
    std::printf("  vehicle %zu group errors %%:", k);
    for (int i = 0; i < kHalfCarGroupCount; ++i)
      std::printf(" %+.1f", 100 * (i < 9 ? std::exp(g(i) - t(i)) - 1 : g(i) / t(i) - 1));
    std::printf("\n");
  }
  EXPECT_LE(be, 0.05);
}

TEST(ShiftedOnGrid, MovesAProfileByTheShiftAndHoldsTheEnds) {
  const double h = 0.05, wavelength = 1.5, shift = 0.123;
  Eigen::VectorXd y(400);
  for (Eigen::Index j = 0; j < y.size(); ++j) y(j) = std::sin(2 * M_PI * j * h / wavelength);
  const Eigen::VectorXd out = shifted_on_grid(y, h, shift);
  double worst = 0;
  for (Eigen::Index j = 1; j + 4 < y.size(); ++j)
    worst = std::max(worst, std::abs(out(j) - std::sin(2 * M_PI * (j * h + shift) / wavelength)));
  std::printf("1.5 m sine moved 0.123 m on a 0.05 m grid: worst error %.2e of its amplitude\n", worst);
  EXPECT_LT(worst, 2e-3);
  EXPECT_EQ(out(y.size() - 1), y(y.size() - 1));  // beyond the end: the end value
  EXPECT_EQ(shifted_on_grid(y, h, 0.0), y);
}

// A vehicle whose passes are registered 15 cm off (as a registration with a wrong vehicle
// model leaves them, consensus.h): with the shift searched the misregistration comes
// back and the profiles agree again; without it the search can only bend the parameters.
TEST(HalfCarConsensus, ShiftSearchUndoesAVehicleMisregistration) {
  const auto v = table4();
  const std::vector<HalfCarParameters> truth{v[0], v[1], v[2]};
  Fleet f{testing::paper_road(8), {}};
  std::vector<FleetPassInput> passes;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    testing::PassSimulation sim;
    sim.speed_mps = 20.0 + static_cast<double>(k);
    passes.push_back(testing::simulate_pass(f.road, "veh-" + std::to_string(k), &truth[k], nullptr, sim));
  }
  for (double& c : passes[1].front_chainage_m) c += 0.15;
  f.data = prepare_fleet_data(passes);
  ConsensusOptions o;
  o.half_car_start.assign(truth.begin(), truth.end());
  o.search_vehicle_shift = false;
  const ConsensusResult fixed = solve_consensus(f.data, o);
  o.search_vehicle_shift = true;
  const ConsensusResult searched = solve_consensus(f.data, o);
  const double relative = searched.vehicle_shift_m[1] - 0.5 * (searched.vehicle_shift_m[0] + searched.vehicle_shift_m[2]);
  std::printf("misregistered by 0.15 m: without the shift J %.3e, band error %.4f; with it J %.3e, band error %.4f, "
              "shifts %+.4f %+.4f %+.4f m\n",
              fixed.objective, consensus_band_error(f, fixed), searched.objective, consensus_band_error(f, searched),
              searched.vehicle_shift_m[0], searched.vehicle_shift_m[1], searched.vehicle_shift_m[2]);
  EXPECT_NEAR(relative, 0.15, 0.01);
  EXPECT_LT(searched.objective, 0.2 * fixed.objective);
  EXPECT_LT(consensus_band_error(f, searched), consensus_band_error(f, fixed));
}

// The vehicles with unsprung masses a fiftieth and tyres ten times softer: static tyre
// deflections of 26-62 cm, like no road vehicle.
std::vector<HalfCarParameters> unlike_road_vehicles(std::vector<HalfCarParameters> vehicles) {
  for (auto& p : vehicles) {
    p.mu1_kg *= 0.02, p.mu2_kg *= 0.02;
    p.Kt1_N_per_m *= 0.1, p.Kt2_N_per_m *= 0.1;
  }
  return vehicles;
}

// Started from vehicles unlike road vehicles (above), the refine with the plausibility
// penalty ends among road vehicles, where the consensus is.
TEST(HalfCarConsensus, PlausibilityPenaltyBringsTheSearchBackAmongRoadVehicles) {
  const auto v = table4();
  const std::vector<HalfCarParameters> truth{v[0], v[1], v[2]};
  const Fleet f = half_car_fleet(truth);
  const std::vector<HalfCarParameters> start = unlike_road_vehicles(truth);
  const auto worst_excess = [](const ConsensusResult& r) {
    double worst = 0.0;
    for (const auto& p : r.half_car)
      for (double e : plausibility_excess(p)) worst = std::max(worst, std::abs(e));
    return worst;
  };
  ConsensusOptions o;
  o.half_car_start.assign(start.begin(), start.end());
  o.plausibility_weight = 0.0;
  const ConsensusResult free = solve_consensus(f.data, o);
  o.plausibility_weight = 1.0;
  const ConsensusResult held = solve_consensus(f.data, o);
  std::printf("implausible start: without the penalty J %.3e, band error %.4f, worst log-excess %.2f; with it "
              "J %.3e, band error %.4f, worst log-excess %.3f\n",
              free.objective, consensus_band_error(f, free), worst_excess(free), held.objective,
              consensus_band_error(f, held), worst_excess(held));
  EXPECT_LE(worst_excess(held), 0.05);
  EXPECT_LE(consensus_band_error(f, held), 0.05);
}

// A second start (half_car_alternative_start): the LM runs from both and keeps the end of
// lower cost. From vehicles no road vehicle looks like and without the plausibility penalty
// (the test above) the search ends far from the consensus; given the truth as the second
// start it keeps that one; given the bad start second, it keeps the first (the truth's).
TEST(HalfCarConsensus, SecondStartKeepsTheEndOfLowerCost) {
  const auto v = table4();
  const std::vector<HalfCarParameters> truth{v[0], v[1], v[2]};
  const Fleet f = half_car_fleet(truth);
  const std::vector<HalfCarParameters> bad = unlike_road_vehicles(truth);
  ConsensusOptions o;
  o.plausibility_weight = 0.0;
  o.half_car_start.assign(bad.begin(), bad.end());
  const ConsensusResult alone = solve_consensus(f.data, o);
  EXPECT_FALSE(alone.alternative_start_run);
  o.half_car_alternative_start.assign(truth.begin(), truth.end());
  const ConsensusResult both = solve_consensus(f.data, o);
  o.half_car_start.assign(truth.begin(), truth.end());
  o.half_car_alternative_start.assign(bad.begin(), bad.end());
  const ConsensusResult swapped = solve_consensus(f.data, o);
  std::printf("bad start alone: J %.3e, band error %.4f; truth as second start: J %.3e, band error %.4f (kept %d); "
              "swapped: J %.3e (kept %d)\n",
              alone.objective, consensus_band_error(f, alone), both.objective, consensus_band_error(f, both),
              int(both.alternative_start_kept), swapped.objective, int(swapped.alternative_start_kept));
  EXPECT_GT(consensus_band_error(f, alone), 0.2);
  EXPECT_TRUE(both.alternative_start_run);
  EXPECT_TRUE(both.alternative_start_kept);
  EXPECT_LT(both.objective, 0.1 * alone.objective);
  EXPECT_LE(consensus_band_error(f, both), 0.05);
  EXPECT_TRUE(swapped.alternative_start_run);
  EXPECT_FALSE(swapped.alternative_start_kept);
  EXPECT_EQ(swapped.objective, both.objective);
}

// The wheel restart (half_car_wheel_restart): after the LM, every vehicle's wheel groups
// go back to the start with its body groups as found, and the LM runs again. Started from
// soft, over-damped suspensions and heavy bodies in pitch with the true wheels, and
// without the plausibility penalty, the LM moves the wheels to make up for the body and
// ends far from the consensus; the restart from the body it found ends there.
TEST(HalfCarConsensus, WheelRestartFromTheBodyFoundEndsAtTheConsensus) {
  const auto v = table4();
  const std::vector<HalfCarParameters> truth{v[0], v[1], v[2], v[3]};
  const Fleet f = half_car_fleet(truth);
  std::vector<HalfCarParameters> start = truth;
  for (auto& p : start) {
    p.Ks1_N_per_m *= 0.7, p.Ks2_N_per_m *= 0.7;
    p.Cs1_Ns_per_m *= 2.0, p.Cs2_Ns_per_m *= 2.0;
    p.Is_kgm2 *= 1.3;
  }
  ConsensusOptions o;
  o.plausibility_weight = 0.0;
  o.half_car_start.assign(start.begin(), start.end());
  const ConsensusResult once = solve_consensus(f.data, o);
  o.half_car_wheel_restart = true;
  const ConsensusResult restarted = solve_consensus(f.data, o);
  std::printf("without the restart J %.3e, band error %.4f; with it J %.3e, band error %.4f (kept %d)\n",
              once.objective, consensus_band_error(f, once), restarted.objective, consensus_band_error(f, restarted),
              int(restarted.wheel_restart_kept));
  EXPECT_FALSE(once.wheel_restart_kept);
  EXPECT_GT(consensus_band_error(f, once), 0.2);
  EXPECT_TRUE(restarted.wheel_restart_kept);
  EXPECT_LT(restarted.objective, 0.2 * once.objective);
  EXPECT_LE(consensus_band_error(f, restarted), 0.02);
}

}  // namespace
}  // namespace roadfleet
