#include "roadfleet/scenario/scenario.h"

#include <GeographicLib/LocalCartesian.hpp>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <numbers>
#include <random>
#include <stdexcept>

#include "roadfleet/passfile/pass_csv.h"
#include "roadfleet/road/tyre_patch.h"
#include "roadfleet/vehicle/reference_vehicles.h"
#include "roadfleet/simulation/axle_road.h"
#include "roadfleet/simulation/exact_forward.h"
#include "roadfleet/simulation/measurement_noise.h"
#include "roadfleet/simulation/newmark_forward.h"
#include "roadfleet/vehicle/vehicle_yaml.h"
#include "roadfleet/yaml_file/yaml_file.h"

namespace roadfleet {
namespace {

constexpr int kSubsteps = 4;          // exact model runs at dt / 4
constexpr double kRunUp_m = 60.0;     // driven before recording starts
constexpr double kProfileMargin_m = 100.0;

Vehicle perturbed_vehicle(const ScenarioConfig& c, std::size_t index, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> factor(1.0 - c.parameter_spread, 1.0 + c.parameter_spread);
  char id[32];
  std::snprintf(id, sizeof id, "veh-%02zu", index + 1);
  if (c.model == VehicleModel::sprung_mass) {
    SprungMassParameters p = kFigure3SprungMass;
    p.m_kg *= factor(rng);
    p.k_N_per_m *= factor(rng);
    return {id, p};
  }
  auto a = to_array(kTable1HalfCar);
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!kHalfCarParameterNames[i].starts_with("D")) a[i] *= factor(rng);  // geometry as Table 4: fixed
  HalfCarParameters p = half_car_from_array(a);
  if (c.wheelbase_m > 0) {
    const double f = p.D1_m / p.wheelbase_m(), scale = c.wheelbase_m / p.wheelbase_m();
    p.D1_m = f * c.wheelbase_m;
    p.D2_m = (1 - f) * c.wheelbase_m;
    p.Is_kgm2 *= scale * scale;  // the dynamic index Is / (ms D1 D2) stays Table 1's (1.02)
  }
  return {id, p};
}

// Smooth speed history between the configured bounds: two slow sinusoids.
struct SpeedHistory {
  double mid, amp, t1, t2, p1, p2;
  double at(double t) const {
    return mid + amp * (0.6 * std::sin(2 * std::numbers::pi * t / t1 + p1) + 0.4 * std::sin(2 * std::numbers::pi * t / t2 + p2));
  }
};

// Pass k starts at 08:00 + 10 k minutes of start_utc_date, on the following days past
// midnight (a fleet of more than 96 passes used to get hour 24 and later, which no parser takes).
std::string utc_at(const ScenarioConfig& c, std::size_t pass_index) {
  int y = 0, mo = 0, d = 0;
  char tail = 0;
  if (std::sscanf(c.start_utc_date.c_str(), "%4d-%2d-%2d%c", &y, &mo, &d, &tail) != 3)
    throw std::invalid_argument("scenario.start_utc_date: expected YYYY-MM-DD, got '" + c.start_utc_date + "'");
  std::tm tm{};
  tm.tm_year = y - 1900;
  tm.tm_mon = mo - 1;
  tm.tm_mday = d;
  tm.tm_hour = 8;
  const std::time_t t = timegm(&tm) + static_cast<std::time_t>(600 * pass_index);
  std::tm out{};
  gmtime_r(&t, &out);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &out);
  return buf;
}

// One pass; `direction` -1 drives from the far end towards chainage 0 (travelled
// distance u, chainage L - u), mirrored start offset.
Pass drive(const ScenarioConfig& c, const Road& road, const RoadProfile& profile, const Vehicle& vehicle,
           std::size_t pass_index, int direction, std::mt19937_64& rng, std::vector<double>& true_chainage_m) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double dt = 1.0 / c.sample_rate_hz, dtf = dt / kSubsteps;
  const SpeedHistory speed{0.5 * (c.speed_min_mps + c.speed_max_mps), 0.5 * (c.speed_max_mps - c.speed_min_mps),
                           20.0 + 20.0 * u01(rng), 7.0 + 6.0 * u01(rng), 2 * std::numbers::pi * u01(rng),
                           2 * std::numbers::pi * u01(rng)};
  const double record_from_m = c.max_start_offset_m * u01(rng);
  const double record_to_m = road.length_m() - 5.0 * u01(rng);
  // Front-axle travelled distance at every fine step from the run-up start to the recording end.
  std::vector<double> travelled{record_from_m - kRunUp_m}, speeds{speed.at(0)};
  while (travelled.back() < record_to_m) {
    const double t = static_cast<double>(travelled.size()) * dtf;
    speeds.push_back(speed.at(t));
    travelled.push_back(travelled.back() + 0.5 * dtf * (speeds[speeds.size() - 2] + speeds.back()));
  }
  std::vector<double> chainage = travelled;
  if (direction < 0)
    for (double& x : chainage) x = road.length_m() - x;
  const auto road_at = [&](double x) { return profile.at(x); };
  const bool half_car = vehicle.model() == VehicleModel::half_car;
  const double wheelbase = half_car ? std::get<HalfCarParameters>(vehicle.parameters).wheelbase_m() : 0.0;
  const AxleRoadInputs in = road_under_axles(road_at, chainage, wheelbase, direction);

  std::vector<double> accel, pitch_rate;
  if (half_car) {
    const auto& p = std::get<HalfCarParameters>(vehicle.parameters);
    const auto resp = simulate_half_car_exact(p, in.axle1_m, in.axle2_m, dtf,
                                              half_car_static_state(p, in.axle1_m[0], in.axle2_m[0]));
    accel = resp.body_accel_mps2();
    pitch_rate = resp.pitch_rate_radps();
  } else {
    const auto resp = simulate_sprung_mass_exact(std::get<SprungMassParameters>(vehicle.parameters), in.axle1_m, dtf,
                                                 in.axle1_m[0]);
    accel = resp.a_mps2;
  }
  // Recording: every kSubsteps-th fine step from the first one past record_from_m.
  std::size_t first = 0;
  while (travelled[first] < record_from_m) ++first;
  Pass pass;
  pass.vehicle_id = vehicle.vehicle_id;
  pass.model = vehicle.model();
  pass.start_utc = utc_at(c, pass_index);
  std::vector<double> rec_accel, rec_rate;
  true_chainage_m.clear();
  for (std::size_t j = first; j < chainage.size(); j += kSubsteps) {
    pass.t_s.push_back(static_cast<double>(pass.t_s.size()) * dt);
    true_chainage_m.push_back(chainage[j]);
    rec_accel.push_back(accel[j]);
    if (half_car) rec_rate.push_back(pitch_rate[j]);
  }
  pass.accel_z_mps2 = add_measurement_noise(rec_accel, c.snr_power_ratio, rng);
  if (half_car) pass.pitch_rate_radps = add_measurement_noise(rec_rate, c.snr_power_ratio, rng);

  std::normal_distribution<double> gps(0.0, c.gps_error_m), gps_speed(0.0, c.gps_speed_error_mps);
  const std::size_t fix_every = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(c.sample_rate_hz / c.gps_rate_hz)));
  for (std::size_t i = 0; i < pass.t_s.size(); i += fix_every) {
    const std::size_t j = first + i * kSubsteps;
    const GeoPoint truth = point_at_chainage(road, chainage[j]);
    const GeographicLib::LocalCartesian local(truth.lat_deg, truth.lon_deg, 0.0);
    double lat, lon, h;
    local.Reverse(gps(rng), gps(rng), 0.0, lat, lon, h);
    pass.fixes.push_back({i, lat, lon, std::max(0.0, speeds[j] + gps_speed(rng))});
  }
  return pass;
}

template <typename T>
void read_field(const YAML::Node& node, const char* key, T& out, const std::string& source) {
  if (!node[key]) return;
  try {
    out = node[key].as<T>();
  } catch (const YAML::Exception&) {
    throw std::runtime_error(source + ": " + key + ": expected a " + (std::is_same_v<T, std::string> ? "string" : "number"));
  }
}

}  // namespace

RoadProfile deteriorate_profile(const RoadProfile& raw, const ScenarioConfig& c, std::uint64_t salt) {
  if (c.deteriorated_sections.empty()) return raw;
  constexpr double kRamp_m = 5.0;
  RoadProfile p = raw;
  const double L = c.section_length_m;
  // Scale: weight 1 inside each deteriorated section, cosine ramps over its first and last 5 m.
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double x = p.chainage_m(i);
    double w = 0;
    for (std::size_t k : c.deteriorated_sections) {
      const double a = static_cast<double>(k) * L, b = a + L;
      if (x < a || x > b) continue;
      const double edge = std::min(x - a, b - x);
      w = std::max(w, edge >= kRamp_m ? 1.0 : 0.5 - 0.5 * std::cos(std::numbers::pi * edge / kRamp_m));
    }
    p.elevation_m[i] *= 1.0 + (c.deterioration_factor - 1.0) * w;
  }
  // Potholes, their own random stream so the rest of the scenario does not change.
  std::mt19937_64 rng(c.seed + 7919 + salt);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (std::size_t k : c.deteriorated_sections)
    for (std::size_t n = 0; n < c.potholes_per_section; ++n) {
      const double len = 0.6 + 0.6 * u01(rng), depth = c.pothole_depth_m * (0.5 + 0.5 * u01(rng));
      const double at = static_cast<double>(k) * L + kRamp_m + (L - 2 * kRamp_m - len) * u01(rng);
      for (std::size_t i = 0; i < p.size(); ++i) {
        const double u = (p.chainage_m(i) - at) / len;
        if (u > 0 && u < 1) p.elevation_m[i] -= depth * (0.5 - 0.5 * std::cos(2 * std::numbers::pi * u));
      }
    }
  return p;
}

ScenarioConfig load_scenario_config(const std::filesystem::path& path) {
  const std::string source = path.string();
  const YAML::Node root = load_yaml_file(path);
  const YAML::Node node = root["scenario"] ? root["scenario"] : root;
  reject_unknown_keys(node,
                      {"road_id", "road_length_m", "turn_deg", "origin_lat_deg", "origin_lon_deg", "heading_deg",
                       "section_length_m", "road_class", "model", "vehicles", "passes_per_vehicle",
                       "reverse_passes_per_vehicle", "parameter_spread", "wheelbase_m", "speed_min_mps",
                       "speed_max_mps", "sample_rate_hz", "gps_rate_hz", "gps_error_m", "gps_speed_error_mps",
                       "snr_power_ratio", "max_start_offset_m", "start_utc_date", "seed", "drive_seed",
                       "deteriorated_sections", "deterioration_factor", "potholes_per_section", "pothole_depth_m"},
                      source, root["scenario"] ? "scenario" : "");
  ScenarioConfig c;
  std::string road_class = to_string(c.road_class), model = std::string(to_string(c.model)), snr = "100";
  read_field(node, "road_id", c.road_id, source);
  read_field(node, "road_length_m", c.road_length_m, source);
  read_field(node, "turn_deg", c.turn_deg, source);
  read_field(node, "origin_lat_deg", c.origin.lat_deg, source);
  read_field(node, "origin_lon_deg", c.origin.lon_deg, source);
  read_field(node, "heading_deg", c.heading_deg, source);
  read_field(node, "section_length_m", c.section_length_m, source);
  read_field(node, "road_class", road_class, source);
  read_field(node, "model", model, source);
  read_field(node, "vehicles", c.vehicles, source);
  read_field(node, "passes_per_vehicle", c.passes_per_vehicle, source);
  read_field(node, "reverse_passes_per_vehicle", c.reverse_passes_per_vehicle, source);
  read_field(node, "parameter_spread", c.parameter_spread, source);
  read_field(node, "wheelbase_m", c.wheelbase_m, source);
  read_field(node, "speed_min_mps", c.speed_min_mps, source);
  read_field(node, "speed_max_mps", c.speed_max_mps, source);
  read_field(node, "sample_rate_hz", c.sample_rate_hz, source);
  read_field(node, "gps_rate_hz", c.gps_rate_hz, source);
  read_field(node, "gps_error_m", c.gps_error_m, source);
  read_field(node, "gps_speed_error_mps", c.gps_speed_error_mps, source);
  read_field(node, "snr_power_ratio", snr, source);
  read_field(node, "max_start_offset_m", c.max_start_offset_m, source);
  read_field(node, "start_utc_date", c.start_utc_date, source);
  read_field(node, "seed", c.seed, source);
  read_field(node, "drive_seed", c.drive_seed, source);
  read_field(node, "deterioration_factor", c.deterioration_factor, source);
  read_field(node, "potholes_per_section", c.potholes_per_section, source);
  read_field(node, "pothole_depth_m", c.pothole_depth_m, source);
  if (node["deteriorated_sections"]) {
    try {
      c.deteriorated_sections = node["deteriorated_sections"].as<std::vector<std::size_t>>();
    } catch (const YAML::Exception&) {
      throw std::runtime_error(source + ": deteriorated_sections: expected a list of section indices, e.g. [3, 4]");
    }
  }
  try {
    c.road_class = parse_iso8608_class(road_class);
  } catch (const std::exception&) {
    throw std::runtime_error(source + ": road_class: expected a letter A-H, got '" + road_class + "'");
  }
  const auto m = parse_vehicle_model(model);
  if (!m) throw std::runtime_error(source + ": model: expected half_car or sprung_mass, got '" + model + "'");
  c.model = *m;
  c.snr_power_ratio = (snr == "inf" || snr == ".inf") ? INFINITY : std::stod(snr);
  if (!(c.speed_min_mps > 0) || c.speed_max_mps < c.speed_min_mps)
    throw std::runtime_error(source + ": speed_min_mps/speed_max_mps: need 0 < min <= max");
  if (c.wheelbase_m < 0) throw std::runtime_error(source + ": wheelbase_m: must be > 0 (or 0 for Table 1's)");
  if (c.vehicles == 0 || c.passes_per_vehicle == 0) throw std::runtime_error(source + ": vehicles and passes_per_vehicle must be >= 1");
  if (!(c.road_length_m > c.max_start_offset_m + 50)) throw std::runtime_error(source + ": road_length_m too short for max_start_offset_m");
  if (!(c.deterioration_factor > 0)) throw std::runtime_error(source + ": deterioration_factor: must be > 0");
  if (!(c.pothole_depth_m >= 0)) throw std::runtime_error(source + ": pothole_depth_m: must be >= 0");
  const auto n_sections = static_cast<std::size_t>(std::ceil(c.road_length_m / c.section_length_m - 1e-6));
  for (std::size_t k : c.deteriorated_sections)
    if (k >= n_sections)
      throw std::runtime_error(source + ": deteriorated_sections: " + std::to_string(k) + " is not a section of the road (0.." +
                               std::to_string(n_sections - 1) + ")");
  return c;
}

Scenario simulate_scenario(const ScenarioConfig& c) {
  Scenario s;
  s.config = c;
  auto spec = smooth_curved_road_spec(c.road_id, c.origin, c.heading_deg, c.road_length_m, c.turn_deg);
  spec.section_length_m = c.section_length_m;
  s.network = generate_road_network({spec});
  const Road& road = s.network.network.roads().front();

  std::mt19937_64 rng(c.seed);
  Iso8608Options road_options;
  road_options.start_m = -kProfileMargin_m;
  road_options.max_frequency_cycles_per_m = 10.0;  // 0.1 m: below that the tyre patch averages it out
  const RoadProfile raw = generate_iso8608_profile(c.road_class, road.length_m() + 2 * kProfileMargin_m, 0.02,
                                                   c.seed, road_options);
  s.true_profile = tyre_patch_filter(deteriorate_profile(raw, c, 0));
  if (c.reverse_passes_per_vehicle > 0)
    s.true_profile_reverse = tyre_patch_filter(deteriorate_profile(
        generate_iso8608_profile(c.road_class, road.length_m() + 2 * kProfileMargin_m, 0.02, c.seed + 1, road_options),
        c, 1));

  for (std::size_t v = 0; v < c.vehicles; ++v) s.vehicles.push_back(perturbed_vehicle(c, v, rng));
  if (c.drive_seed != 0) rng.seed(c.drive_seed);  // same road and fleet, other drives
  std::size_t pass_index = 0;
  for (std::size_t k = 0; k < c.passes_per_vehicle; ++k)
    for (const Vehicle& vehicle : s.vehicles) {
      s.true_chainage_m.emplace_back();
      s.passes.push_back(drive(c, road, s.true_profile, vehicle, pass_index++, +1, rng, s.true_chainage_m.back()));
    }
  for (std::size_t k = 0; k < c.reverse_passes_per_vehicle; ++k)
    for (const Vehicle& vehicle : s.vehicles) {
      s.true_chainage_m.emplace_back();
      s.passes.push_back(
          drive(c, road, s.true_profile_reverse, vehicle, pass_index++, -1, rng, s.true_chainage_m.back()));
    }
  return s;
}

const RoadProfile& true_profile(const Scenario& s, TravelDirection direction) {
  return direction == TravelDirection::reverse && s.true_profile_reverse.size() > 0 ? s.true_profile_reverse
                                                                                    : s.true_profile;
}

std::string pass_file_name(const Pass& pass) {
  std::string t = pass.start_utc;
  for (char& ch : t)
    if (ch == ':') ch = '-';
  return pass.vehicle_id + "_" + t + ".csv";
}

void write_scenario(const std::filesystem::path& dir, const Scenario& s) {
  std::filesystem::create_directories(dir / "passes");
  std::filesystem::create_directories(dir / "truth");
  std::ofstream(dir / "roads.geojson") << s.network.geojson.dump(1) << "\n";
  for (const Pass& p : s.passes) write_pass_csv(dir / "passes" / pass_file_name(p), p);
  save_vehicles(dir / "truth" / "vehicles.yaml", s.vehicles);
  const auto write_profile = [&](const RoadProfile& profile, const char* direction) {
    std::ofstream prof(dir / "truth" / ("profile_" + s.config.road_id + "_" + direction + ".csv"));
    prof << "chainage_m,elevation_m\n";
    char line[64];
    for (std::size_t i = 0; i < profile.size(); ++i) {
      std::snprintf(line, sizeof line, "%.3f,%.9e\n", profile.chainage_m(i), profile.elevation_m[i]);
      prof << line;
    }
  };
  write_profile(s.true_profile, "fwd");
  if (s.true_profile_reverse.size() > 0) write_profile(s.true_profile_reverse, "rev");
}

}  // namespace roadfleet
