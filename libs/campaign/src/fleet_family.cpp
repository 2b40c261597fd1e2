#include "roadfleet/campaign/fleet_family.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "roadfleet/vehicle/reference_vehicles.h"

namespace roadfleet {
namespace {

constexpr std::array<FleetFamily, 4> kFamilies{FleetFamily::paper_table4, FleetFamily::table1_spread30,
                                               FleetFamily::mixed, FleetFamily::sprung_mass};

double uniform(const ParameterRange& r, std::mt19937_64& rng) {
  return std::uniform_real_distribution<double>(r.min, r.max)(rng);
}

std::string vehicle_id(const std::string& kind, std::size_t index) {
  char id[32];
  std::snprintf(id, sizeof id, "%s-%02zu", kind.c_str(), index + 1);
  return id;
}

}  // namespace

std::string_view to_string(FleetFamily f) {
  switch (f) {
    case FleetFamily::paper_table4: return "paper_table4";
    case FleetFamily::table1_spread30: return "table1_spread30";
    case FleetFamily::mixed: return "mixed";
    case FleetFamily::sprung_mass: return "sprung_mass";
  }
  return "?";
}

FleetFamily parse_fleet_family(std::string_view text) {
  for (FleetFamily f : kFamilies)
    if (to_string(f) == text) return f;
  throw std::invalid_argument("fleet family: expected paper_table4, table1_spread30, mixed or sprung_mass, got '" +
                              std::string(text) + "'");
}

const std::vector<VehicleTypeRanges>& mixed_vehicle_types() {
  // {ms, wheelbase, D1/L, f_front, f_rear, zeta, DI, mu1, mu2, Kt1, Kt2}; see the header.
  static const std::vector<VehicleTypeRanges> types{
      {"car", {1000, 1800}, {2.5, 3.0}, {0.38, 0.50}, {1.0, 1.35}, {1.1, 1.5}, {0.2, 0.4}, {0.8, 1.2},
       {60, 100}, {60, 100}, {3.5e5, 5.0e5}, {3.5e5, 5.0e5}},
      {"van", {1800, 3500}, {3.0, 4.0}, {0.40, 0.52}, {1.2, 1.6}, {1.3, 1.8}, {0.2, 0.4}, {0.8, 1.2},
       {120, 200}, {150, 250}, {5.0e5, 9.0e5}, {5.0e5, 9.0e5}},
      {"bus", {10000, 18000}, {5.0, 7.0}, {0.55, 0.65}, {1.0, 1.5}, {1.1, 1.6}, {0.15, 0.35}, {0.8, 1.2},
       {600, 1000}, {900, 1500}, {1.6e6, 2.0e6}, {3.0e6, 4.0e6}},
      {"truck", {8000, 18000}, {4.0, 6.5}, {0.40, 0.55}, {1.1, 1.8}, {1.5, 2.5}, {0.08, 0.3}, {0.8, 1.2},
       {500, 900}, {900, 1400}, {1.5e6, 2.0e6}, {3.0e6, 4.0e6}},
  };
  return types;
}

HalfCarParameters draw_vehicle_of_type(const VehicleTypeRanges& t, std::mt19937_64& rng) {
  HalfCarParameters p;
  p.ms_kg = uniform(t.ms_kg, rng);
  const double wheelbase = uniform(t.wheelbase_m, rng);
  p.D1_m = uniform(t.front_cg_fraction, rng) * wheelbase;
  p.D2_m = wheelbase - p.D1_m;
  const double front_share = p.ms_kg * p.D2_m / wheelbase, rear_share = p.ms_kg * p.D1_m / wheelbase;
  const double w1 = 2 * std::numbers::pi * uniform(t.front_frequency_hz, rng);
  const double w2 = 2 * std::numbers::pi * uniform(t.rear_frequency_hz, rng);
  p.Ks1_N_per_m = w1 * w1 * front_share;
  p.Ks2_N_per_m = w2 * w2 * rear_share;
  p.Cs1_Ns_per_m = 2 * uniform(t.damping_ratio, rng) * std::sqrt(p.Ks1_N_per_m * front_share);
  p.Cs2_Ns_per_m = 2 * uniform(t.damping_ratio, rng) * std::sqrt(p.Ks2_N_per_m * rear_share);
  p.Is_kgm2 = uniform(t.dynamic_index, rng) * p.ms_kg * p.D1_m * p.D2_m;
  p.mu1_kg = uniform(t.mu1_kg, rng);
  p.mu2_kg = uniform(t.mu2_kg, rng);
  p.Kt1_N_per_m = uniform(t.Kt1_N_per_m, rng);
  p.Kt2_N_per_m = uniform(t.Kt2_N_per_m, rng);
  return p;
}

const std::vector<HalfCarParameters>& paper_table4_fleet() {
  // keenahan2019.yaml half_car_fleet_table4: {ms, Is, mu1, mu2, Ks1, Ks2, Cs1, Cs2, Kt1, Kt2, D1, D2}.
  static const std::vector<HalfCarParameters> fleet{
      {17254, 99535, 790, 1223, 381764, 1053990, 11720, 16367, 1763507, 3694467, 2.375, 2.375},
      {18334, 105768, 723, 1228, 390569, 974042, 9178, 21888, 1648493, 3340706, 2.375, 2.375},
      {17265, 99601, 719, 1156, 408043, 993026, 10633, 21262, 1957895, 3666718, 2.375, 2.375},
      {15790, 91093, 698, 1120, 378317, 1055407, 10037, 20034, 1848174, 3392386, 2.375, 2.375},
      {18683, 107784, 701, 956, 380460, 1097135, 9605, 23745, 1924673, 3271068, 2.375, 2.375},
      {17885, 103181, 765, 1110, 383341, 1121343, 9119, 17528, 1537987, 3960334, 2.375, 2.375},
  };
  return fleet;
}

std::vector<Vehicle> draw_fleet(FleetFamily family, std::size_t n, std::mt19937_64& rng) {
  std::vector<Vehicle> out;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const auto scaled = [&](std::array<double, kHalfCarParameterCount> a, double spread, bool geometry) {
    std::uniform_real_distribution<double> f(1.0 - spread, 1.0 + spread);
    for (std::size_t i = 0; i < a.size(); ++i)
      if (geometry || !kHalfCarParameterNames[i].starts_with("D")) a[i] *= f(rng);
    return half_car_from_array(a);
  };
  for (std::size_t i = 0; i < n; ++i) {
    switch (family) {
      case FleetFamily::paper_table4: {
        const HalfCarParameters& p = paper_table4_fleet()[i % paper_table4_fleet().size()];
        out.push_back({vehicle_id("veh", i), i < paper_table4_fleet().size() ? p : scaled(to_array(p), 0.05, false)});
        break;
      }
      case FleetFamily::table1_spread30:
        out.push_back({vehicle_id("veh", i), scaled(to_array(kTable1HalfCar), 0.30, true)});
        break;
      case FleetFamily::mixed: {
        const double u = u01(rng);
        const auto& types = mixed_vehicle_types();
        const std::size_t k = u < 0.30 ? 0 : u < 0.55 ? 1 : u < 0.80 ? 2 : 3;
        out.push_back({vehicle_id(types[k].kind, i), draw_vehicle_of_type(types[k], rng)});
        break;
      }
      case FleetFamily::sprung_mass: {
        std::uniform_real_distribution<double> f(0.7, 1.3);
        SprungMassParameters p = kFigure3SprungMass;
        p.m_kg *= f(rng);
        p.k_N_per_m *= f(rng);
        out.push_back({vehicle_id("sm", i), p});
        break;
      }
    }
    if (const auto* hc = std::get_if<HalfCarParameters>(&out.back().parameters)) validate(*hc);
  }
  return out;
}

}  // namespace roadfleet
