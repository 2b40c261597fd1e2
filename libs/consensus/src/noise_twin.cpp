#include "roadfleet/consensus/noise_twin.h"

#include <cmath>
#include <cstdint>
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

// FNV-1a over what tells one pass from another: its vehicle, length and the bits of its
// first and last measured samples (not its chainage: the registration moves that, by
// amounts that differ in the last bits with the order the passes are summed in).
std::uint64_t content_key(const FleetPassInput& p) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  const auto mix = [&](const void* data, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 0x100000001b3ull;
  };
  mix(p.vehicle_id.data(), p.vehicle_id.size());
  const std::uint64_t n = p.accel_mps2.size();
  mix(&n, sizeof n);
  for (const std::vector<double>* v : {&p.accel_mps2, &p.pitch_rate_radps})
    if (!v->empty()) mix(&v->front(), sizeof(double)), mix(&v->back(), sizeof(double));
  return h;
}

}  // namespace

std::vector<FleetPassInput> noise_twin_passes(std::span<const FleetPassInput> passes, std::uint64_t seed) {
  std::vector<FleetPassInput> twins;
  twins.reserve(passes.size());
  for (const FleetPassInput& p : passes) {
    std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull ^ content_key(p));
    FleetPassInput t = p;
    t.accel_mps2 = white_noise_like(p.accel_mps2, p.dt_s, rng);
    if (!p.pitch_rate_radps.empty()) t.pitch_rate_radps = white_noise_like(p.pitch_rate_radps, p.dt_s, rng);
    twins.push_back(std::move(t));
  }
  return twins;
}

}  // namespace roadfleet
