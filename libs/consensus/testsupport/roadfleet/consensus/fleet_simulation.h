#pragma once
// Synthetic fleet data for tests, benchmarks and studies (header-only; needs
// roadfleet::simulation and roadfleet::road). The paper's set-up: ISO 8608 class A road,
// 0.24 m tyre-patch filter, 1 kHz sampling; data from the exact state-space model run at
// dt / substeps and decimated (nothing of Newmark in the data), the vehicle already
// moving when the recording starts (lead-in driven, then recorded).
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "roadfleet/consensus/fleet_data.h"
#include "roadfleet/road/iso8608.h"
#include "roadfleet/road/tyre_patch.h"
#include "roadfleet/simulation/axle_road.h"
#include "roadfleet/simulation/exact_forward.h"
#include "roadfleet/simulation/measurement_noise.h"

namespace roadfleet::testing {

struct PassSimulation {
  double dt_s = 0.001;
  int substeps = 4;
  double speed_mps = 20.0;
  /// Relative sinusoidal speed variation (period 7 s); 0 = constant speed.
  double speed_variation = 0.0;
  double lead_in_m = 30.0;        ///< driven before the recording starts
  double recorded_m = 100.0;      ///< recorded distance (paper: 100 m, 5000 samples at 20 m/s)
  double start_m = 3.0;           ///< front axle chainage at the start of the lead-in
  double snr = std::numeric_limits<double>::infinity();
  std::uint64_t noise_seed = 1;
};

/// Class A road (paper), tyre-patch filtered, long enough for lead-in + record + margin.
inline RoadProfile paper_road(std::uint64_t seed, double length_m = 160.0, double spacing_m = 0.01,
                              Iso8608Class cls = Iso8608Class::A) {
  return tyre_patch_filter(generate_iso8608_profile(cls, length_m, spacing_m, seed));
}

inline FleetPassInput simulate_pass(const RoadProfile& road, const std::string& id, const HalfCarParameters* hc,
                                    const SprungMassParameters* sm, const PassSimulation& s) {
  const double dtf = s.dt_s / s.substeps;
  const double total_m = s.lead_in_m + s.recorded_m;
  const std::size_t nf = static_cast<std::size_t>(std::ceil(total_m / (s.speed_mps * (1 - s.speed_variation)) / dtf)) + 8;
  std::vector<double> v(nf);
  for (std::size_t i = 0; i < nf; ++i)
    v[i] = s.speed_mps * (1.0 + s.speed_variation * std::sin(2 * std::numbers::pi * static_cast<double>(i) * dtf / 7.0));
  const double wheelbase = hc ? hc->wheelbase_m() : 0.0;
  auto c = chainage_from_speed(v, dtf, s.start_m + wheelbase);
  const auto road_fn = [&](double x) { return road.at(x); };
  std::size_t skip = 0, end = 0;
  while (skip < nf && c[skip * s.substeps] < s.start_m + wheelbase + s.lead_in_m) ++skip;
  end = skip;
  while ((end + 1) * s.substeps < nf && c[end * s.substeps] < s.start_m + wheelbase + total_m) ++end;
  c.resize(end * s.substeps + 1);
  FleetPassInput p;
  p.vehicle_id = id;
  p.dt_s = s.dt_s;
  std::vector<double> accel, rate;
  if (hc) {
    p.model = VehicleModel::half_car;
    p.wheelbase_m = wheelbase;
    const auto in = road_under_axles(road_fn, c, wheelbase);
    const auto r = simulate_half_car_exact(*hc, in.axle1_m, in.axle2_m, dtf);
    for (std::size_t i = skip; i < end; ++i) {
      accel.push_back(r.body_accel_mps2()[i * s.substeps]);
      rate.push_back(r.pitch_rate_radps()[i * s.substeps]);
      p.front_chainage_m.push_back(c[i * s.substeps]);
    }
  } else {
    p.model = VehicleModel::sprung_mass;
    const auto in = road_under_axles(road_fn, c, 0.0);
    const auto r = simulate_sprung_mass_exact(*sm, in.axle1_m, dtf);
    for (std::size_t i = skip; i < end; ++i) {
      accel.push_back(r.a_mps2[i * s.substeps]);
      p.front_chainage_m.push_back(c[i * s.substeps]);
    }
  }
  std::mt19937_64 rng(s.noise_seed);
  p.accel_mps2 = add_measurement_noise(accel, s.snr, rng);
  if (hc) p.pitch_rate_radps = add_measurement_noise(rate, s.snr, rng);
  return p;
}

inline std::vector<double> truth_on_grid(const RoadProfile& road, const FleetData& d) {
  std::vector<double> t;
  for (double x : d.grid_m()) t.push_back(road.at(x));
  return t;
}

}  // namespace roadfleet::testing
