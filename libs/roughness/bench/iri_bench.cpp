#include <benchmark/benchmark.h>

#include <random>

#include "roadfleet/road/iso8608.h"
#include "roadfleet/roughness/iri.h"
#include "roadfleet/roughness/iso8608_class.h"

namespace roadfleet {
namespace {

// 10 km of class C at 0.25 m, 100 m segments (one ST/PR for the whole run).
void BM_IriUniform(benchmark::State& state) {
  const auto p = generate_iso8608_profile(Iso8608Class::C, 10000.0, 0.25, 1);
  for (auto _ : state) benchmark::DoNotOptimize(iri_segments(p, 100.0));
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(p.size()));
}
BENCHMARK(BM_IriUniform);

// Same road at jittered chainages: ST/PR recomputed (5x5 matrix exponential) every step.
void BM_IriIrregular(benchmark::State& state) {
  const auto p = generate_iso8608_profile(Iso8608Class::C, 10000.0, 0.25, 1);
  std::vector<double> x = p.chainages_m();
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (std::size_t i = 1; i + 1 < x.size(); ++i) x[i] += u(rng);
  IriOptions o;
  o.smoothing = IriSmoothing::None;
  for (auto _ : state) benchmark::DoNotOptimize(iri_segments(x, p.elevation_m, 100.0, 0.0, o));
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(x.size()));
}
BENCHMARK(BM_IriIrregular);

void BM_Iso8608Estimate(benchmark::State& state) {
  const auto p = generate_iso8608_profile(Iso8608Class::B, 100.0, 0.02, 3);
  for (auto _ : state) benchmark::DoNotOptimize(estimate_iso8608_class(p));
}
BENCHMARK(BM_Iso8608Estimate);

}  // namespace
}  // namespace roadfleet
