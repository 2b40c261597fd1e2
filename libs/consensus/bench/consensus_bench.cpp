// The paper's 6-vehicle half-car case (Table 4, 100 m class A road, 1 kHz, ~5000 samples
// per pass): seconds per CE generation (population 500, paper-faithful, 72 parameters)
// and per full consensus solve, paper-faithful and improved, on 1 and 2 threads.
// Reference (task brief): NumPy paper-faithful CE vectorised over 500 trials, 3.6 s per generation.
#include <benchmark/benchmark.h>

#include "roadfleet/consensus/consensus.h"
#include "roadfleet/consensus/fleet_simulation.h"
#include "roadfleet/paper/keenahan2019.h"

namespace roadfleet {
namespace {

struct PaperCase {
  FleetData data;
  HalfCarParameters initial;
  PaperCase() {
    const auto t4 = load_keenahan2019(std::string(ROADFLEET_SOURCE_DIR) + "/config/paper/keenahan2019.yaml").table4;
    const auto road = testing::paper_road(8);
    std::vector<FleetPassInput> passes;
    int v = 0;
    for (const auto& p : t4.vehicles) {
      testing::PassSimulation s;
      s.speed_mps = 20.0 + v % 3;
      passes.push_back(testing::simulate_pass(road, "veh-" + std::to_string(v++), &p, nullptr, s));
    }
    data = prepare_fleet_data(passes);
    initial = t4.initial_values;
  }
};

const PaperCase& paper_case() {
  static const PaperCase c;
  return c;
}

void BM_PaperCrossEntropyGeneration(benchmark::State& state) {
  const auto& c = paper_case();
  ConsensusOptions o;
  o.mode = ConsensusMode::PaperCrossEntropy;
  o.half_car_initial = c.initial;
  o.objective.threads = static_cast<unsigned>(state.range(0));
  o.cross_entropy.population = 500;
  o.cross_entropy.max_generations = 5;
  o.cross_entropy.stall_generations = 0;
  for (auto _ : state) benchmark::DoNotOptimize(solve_consensus(c.data, o).objective);
  const double gens = static_cast<double>(state.iterations() * o.cross_entropy.max_generations);
  state.counters["s_per_generation"] = benchmark::Counter(gens, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  std::size_t samples = 0;
  for (const auto& p : c.data.passes) samples += p.body.x_m.size();
  // ~33 flops per axle step (kernel) x 2 axles x samples x population
  state.counters["Gflop_per_s"] = benchmark::Counter(gens * 500.0 * 2.0 * 33.0 * static_cast<double>(samples) * 1e-9,
                                                     benchmark::Counter::kIsRate);
  state.counters["samples_per_pass"] = static_cast<double>(samples) / static_cast<double>(c.data.passes.size());
}
BENCHMARK(BM_PaperCrossEntropyGeneration)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ObjectiveBatch(benchmark::State& state) {  // the objective alone, 500 trials
  const auto& c = paper_case();
  FleetObjectiveOptions oo;
  oo.threads = static_cast<unsigned>(state.range(0));
  const FleetObjective obj(c.data, oo);
  std::vector<HalfCarParameters> trials(500 * c.data.vehicle_count(), c.initial);
  std::vector<double> cost(500);
  for (auto _ : state) {
    obj.evaluate(trials, cost);
    benchmark::DoNotOptimize(cost.data());
  }
}
BENCHMARK(BM_ObjectiveBatch)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ImprovedFullSolve(benchmark::State& state) {
  const auto& c = paper_case();
  ConsensusOptions o;
  o.half_car_initial = c.initial;
  o.objective.threads = static_cast<unsigned>(state.range(0));
  double J = 0;
  for (auto _ : state) J = solve_consensus(c.data, o).objective;
  state.counters["objective"] = J;
}
BENCHMARK(BM_ImprovedFullSolve)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PaperFullSolve(benchmark::State& state) {  // paper-faithful, 200 generations x 500
  const auto& c = paper_case();
  ConsensusOptions o;
  o.mode = ConsensusMode::PaperCrossEntropy;
  o.half_car_initial = c.initial;
  o.objective.threads = static_cast<unsigned>(state.range(0));
  o.cross_entropy.population = 500;
  o.cross_entropy.max_generations = 200;
  o.cross_entropy.max_injections = 3;
  double J = 0;
  for (auto _ : state) J = solve_consensus(c.data, o).objective;
  state.counters["objective"] = J;
}
BENCHMARK(BM_PaperFullSolve)->ArgName("threads")->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace roadfleet
