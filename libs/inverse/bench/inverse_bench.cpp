// Throughput of the direct-integration inverse, single core: samples per second for a
// 100 m pass at 1 kHz (5 000 samples), with and without the band limit of the inputs.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "roadfleet/vehicle/reference_vehicles.h"
#include "roadfleet/inverse/band_limit.h"
#include "roadfleet/inverse/invert_half_car.h"
#include "roadfleet/inverse/invert_sprung_mass.h"
#include "roadfleet/simulation/axle_road.h"
#include "roadfleet/simulation/newmark_forward.h"

namespace roadfleet {
namespace {

constexpr HalfCarParameters kTable1 = kTable1HalfCar;
constexpr std::size_t kSamples = 5000;
constexpr double kDt = 0.001;

HalfCarResponse recorded_pass() {
  const auto c = chainage_from_speed(std::vector<double>(kSamples, 20.0), kDt, 0.0);
  const auto in = road_under_axles([](double x) { return 0.005 * std::sin(2 * std::numbers::pi * x / 3.0); }, c,
                                   kTable1.wheelbase_m());
  return simulate_half_car_newmark(kTable1, in.axle1_m, in.axle2_m, kDt, NewmarkConstants{});
}

InverseOptions options(bool band_limited) {
  InverseOptions o;
  o.band_limit_cutoff_hz = band_limited ? band_limit_cutoff_hz(20.0) : 0.0;
  return o;
}

void BM_InvertHalfCar(benchmark::State& state) {
  const auto pass = recorded_pass();
  const InverseOptions opt = options(state.range(0) != 0);
  for (auto _ : state) {
    auto r = invert_half_car(kTable1, pass.body_accel_mps2(), pass.pitch_rate_radps(), kDt, opt);
    benchmark::DoNotOptimize(r.axle1_m.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kSamples));
}
BENCHMARK(BM_InvertHalfCar)->ArgName("band_limited")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_InvertSprungMass(benchmark::State& state) {
  const auto pass = recorded_pass();
  const InverseOptions opt = options(state.range(0) != 0);
  const SprungMassParameters p{15000, 3.5e6};
  for (auto _ : state) {
    auto r = invert_sprung_mass(p, pass.body_accel_mps2(), kDt, opt);
    benchmark::DoNotOptimize(r.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kSamples));
}
BENCHMARK(BM_InvertSprungMass)->ArgName("band_limited")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The fleet search's inner loop: one axle from precomputed kinematics, per trial.
void BM_AxleProfileFromKinematics(benchmark::State& state) {
  const auto pass = recorded_pass();
  const BodyKinematics body = integrate_body_kinematics(pass.body_accel_mps2(), pass.pitch_rate_radps(), kDt, NewmarkConstants{});
  const auto coeff = front_axle_coefficients(kTable1);
  std::vector<double> out(kSamples);
  for (auto _ : state) {
    axle_profile(body, coeff, NewmarkConstants{}, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kSamples));
}
BENCHMARK(BM_AxleProfileFromKinematics)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace roadfleet
