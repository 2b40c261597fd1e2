// Cost of the Cross-Entropy optimiser itself (sampling, elite selection, update) with a
// trivial objective, so the share of the fleet objective in a real run is known.
#include <benchmark/benchmark.h>

#include "roadfleet/optim/cross_entropy.h"

namespace roadfleet {
namespace {

constexpr int kGenerations = 20;

CrossEntropyOptions bench_options(int population, int dim, bool bounded) {
  CrossEntropyOptions o;
  o.population = population;
  o.initial_mean = Eigen::VectorXd::Constant(dim, 0.5);
  o.initial_std = Eigen::VectorXd::Constant(dim, 1.0);
  if (bounded) {  // tight box: every coordinate goes through the truncated sampler's slow branches
    o.lower = Eigen::VectorXd::Constant(dim, 0.0);
    o.upper = Eigen::VectorXd::Constant(dim, 1.0);
  }
  o.max_generations = kGenerations;
  o.std_tolerance = 0;
  o.stall_generations = 0;
  return o;
}

void run(benchmark::State& state, const CrossEntropyOptions& o) {
  const BatchObjective trivial = [](const Eigen::MatrixXd& x, Eigen::VectorXd& out) {
    out = x.colwise().sum().transpose();
  };
  for (auto _ : state) {
    auto r = cross_entropy_minimize(trivial, o);
    benchmark::DoNotOptimize(r.best_objective);
  }
  state.SetItemsProcessed(state.iterations() * kGenerations);  // items = generations
  state.counters["s_per_generation"] = benchmark::Counter(static_cast<double>(state.iterations() * kGenerations),
                                                        benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_CrossEntropyGeneration(benchmark::State& state) {
  run(state, bench_options(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), state.range(2) != 0));
}
BENCHMARK(BM_CrossEntropyGeneration)
    ->ArgNames({"pop", "dim", "bounded"})
    ->Args({500, 60, 0})
    ->Args({500, 60, 1})
    ->Args({500, 12, 0})
    ->Args({500, 2, 0})
    ->Unit(benchmark::kMillisecond);

void BM_CrossEntropyPerTrialThreads(benchmark::State& state) {
  auto o = bench_options(500, 60, false);
  o.threads = static_cast<unsigned>(state.range(0));
  const TrialObjective trivial = [](const Eigen::VectorXd& x) { return x.sum(); };
  for (auto _ : state) {
    auto r = cross_entropy_minimize(trivial, o);
    benchmark::DoNotOptimize(r.best_objective);
  }
  state.SetItemsProcessed(state.iterations() * kGenerations);
  state.counters["s_per_generation"] = benchmark::Counter(static_cast<double>(state.iterations() * kGenerations),
                                                        benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_CrossEntropyPerTrialThreads)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace roadfleet
