#include "roadfleet/consensus/noise_twin.h"

#include <cmath>
#include <random>

#include "roadfleet/inverse/noise_floor.h"

namespace roadfleet {
namespace {

std::vector<double> white_noise_like(std::span<const double> signal, double dt_s, std::mt19937_64& rng) {
  std::vector<double> out(signal.size(), 0.0);
  if (signal.size() < 256) return out;
  // A one-sided density N is white noise of variance N / (2 dt).
  const double sigma = std::sqrt(noise_floor_density(signal, dt_s) / (2.0 * dt_s));
  std::normal_distribution<double> normal(0.0, 1.0);
  for (double& v : out) v = sigma * normal(rng);
  return out;
}

}  // namespace

std::vector<FleetPassInput> noise_twin_passes(std::span<const FleetPassInput> passes, std::uint64_t seed) {
  std::vector<FleetPassInput> twins;
  twins.reserve(passes.size());
  for (std::size_t i = 0; i < passes.size(); ++i) {
    const FleetPassInput& p = passes[i];
    std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + i);
    FleetPassInput t = p;
    t.accel_mps2 = white_noise_like(p.accel_mps2, p.dt_s, rng);
    if (!p.pitch_rate_radps.empty()) t.pitch_rate_radps = white_noise_like(p.pitch_rate_radps, p.dt_s, rng);
    twins.push_back(std::move(t));
  }
  return twins;
}

}  // namespace roadfleet
