#include "roadfleet/campaign/campaign.h"

#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

#include "roadfleet/passfile/pass_csv.h"
#include "roadfleet/road/tyre_patch.h"
#include "roadfleet/simulation/axle_road.h"
#include "roadfleet/simulation/exact_forward.h"
#include "roadfleet/simulation/measurement_noise.h"
#include "roadfleet/simulation/newmark_forward.h"
#include "roadfleet/vehicle/vehicle_yaml.h"

namespace roadfleet {
namespace {

constexpr double kProfileSpacing_m = 0.02;

// Distinct, reproducible sub-seeds of the campaign seed (SplitMix64 finaliser).
std::uint64_t sub_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

struct Pose {
  GeoPoint point;
  double azimuth_deg;
};

// First / last vertex of a road and the azimuth of travel there (vertex order).
Pose road_start(const Road& r) {
  double s12, azi1, azi2;
  const auto& v = r.vertices;
  GeographicLib::Geodesic::WGS84().Inverse(v[0].lat_deg, v[0].lon_deg, v[1].lat_deg, v[1].lon_deg, s12, azi1, azi2);
  return {v[0], azi1};
}
Pose road_end(const Road& r) {
  double s12, azi1, azi2;
  const auto& v = r.vertices;
  const std::size_t n = v.size();
  GeographicLib::Geodesic::WGS84().Inverse(v[n - 2].lat_deg, v[n - 2].lon_deg, v[n - 1].lat_deg, v[n - 1].lon_deg, s12,
                                           azi1, azi2);
  return {v[n - 1], azi2};
}

GeoPoint geodesic_direct(const Pose& p, double distance_m) {
  GeoPoint out;
  GeographicLib::Geodesic::WGS84().Direct(p.point.lat_deg, p.point.lon_deg, p.azimuth_deg, distance_m, out.lat_deg,
                                          out.lon_deg);
  return out;
}

// The driven route: R1 then (with a network) R2, straight beyond both ends.
class Route {
 public:
  Route(const RoadNetwork& net, const std::vector<std::string>& roads) {
    double offset = 0.0;
    for (const auto& id : roads) {
      legs_.push_back({net.find(id), offset});
      offset += legs_.back().road->length_m();
    }
    length_m_ = offset;
    start_ = road_start(*legs_.front().road);
    end_ = road_end(*legs_.back().road);
  }
  double length_m() const { return length_m_; }
  GeoPoint point(double u) const {
    if (u < 0) return geodesic_direct(start_, u);
    if (u > length_m_) return geodesic_direct(end_, u - length_m_);
    for (std::size_t i = legs_.size(); i-- > 0;)
      if (u >= legs_[i].offset_m || i == 0) return point_at_chainage(*legs_[i].road, u - legs_[i].offset_m);
    return start_.point;
  }

 private:
  struct Leg {
    const Road* road;
    double offset_m;
  };
  std::vector<Leg> legs_;
  double length_m_ = 0.0;
  Pose start_{}, end_{};
};

RoadProfile lane_profile(Iso8608Class c, double length_m, std::uint64_t seed) {
  Iso8608Options o;
  o.start_m = -kCampaignProfileMargin_m;
  o.max_frequency_cycles_per_m = 10.0;  // 0.1 m: below that the tyre patch averages it out
  return tyre_patch_filter(generate_iso8608_profile(c, length_m + 2 * kCampaignProfileMargin_m, kProfileSpacing_m,
                                                    seed, o));
}

// The part [from - margin, to + margin] of a route profile on road chainage (route - offset).
RoadProfile slice(const RoadProfile& p, double offset_m, double length_m) {
  const double from = offset_m - kCampaignProfileMargin_m, to = offset_m + length_m + kCampaignProfileMargin_m;
  const auto i0 = static_cast<std::size_t>(std::max(0.0, std::floor((from - p.start_m) / p.spacing_m + 1e-9)));
  const auto i1 = std::min(p.size() - 1, static_cast<std::size_t>(std::ceil((to - p.start_m) / p.spacing_m - 1e-9)));
  RoadProfile out;
  out.spacing_m = p.spacing_m;
  out.start_m = p.chainage_m(i0) - offset_m;
  out.elevation_m.assign(p.elevation_m.begin() + static_cast<std::ptrdiff_t>(i0),
                         p.elevation_m.begin() + static_cast<std::ptrdiff_t>(i1) + 1);
  return out;
}

std::string utc_at(const std::string& date, std::size_t pass_index) {
  const std::size_t s = 7 * 3600 + 180 * pass_index;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%sT%02zu:%02zu:%02zuZ", date.c_str(), s / 3600 % 24, s / 60 % 60, s % 60);
  return buf;
}

struct DriveInput {
  const CampaignSpec* spec;
  const Route* route;
  const RoadProfile* lane;  // route chainage
  const Vehicle* vehicle;
  std::size_t pass_index;
  int direction;
};

Pass drive(const DriveInput& in, std::mt19937_64& rng, PassTruth& truth) {
  const CampaignSpec& c = *in.spec;
  const double L = in.route->length_m();
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const auto uniform = [&](double a, double b) { return a + (b - a) * u01(rng); };
  const double dt = 1.0 / c.sample_rate_hz, dtf = dt / kCampaignSubsteps;
  const SpeedHistory speed(c.speed_mode, c.speed_min_mps, c.speed_max_mps, rng);
  const double record_from = uniform(-c.start_spread_m, c.start_fraction_max * L);
  const double record_to = L - uniform(-c.end_spread_m, (1.0 - c.end_fraction_min) * L);
  // Travelled distance of the front axle at every fine step, from the run-up start.
  std::vector<double> travelled{record_from - kCampaignRunUp_m}, speeds{speed.at(0)};
  while (travelled.back() < record_to) {
    const double t = static_cast<double>(travelled.size()) * dtf;
    speeds.push_back(speed.at(t));
    travelled.push_back(travelled.back() + 0.5 * dtf * (speeds[speeds.size() - 2] + speeds.back()));
  }
  std::vector<double> u = travelled;  // route chainage
  if (in.direction < 0)
    for (double& x : u) x = L - x;
  const bool half_car = in.vehicle->model() == VehicleModel::half_car;
  const double wheelbase = half_car ? std::get<HalfCarParameters>(in.vehicle->parameters).wheelbase_m() : 0.0;
  const auto road_at = [&](double x) { return in.lane->at(x); };
  const AxleRoadInputs axles = road_under_axles(road_at, u, wheelbase, in.direction);

  std::vector<double> accel, pitch_rate;
  if (half_car) {
    const auto& p = std::get<HalfCarParameters>(in.vehicle->parameters);
    const auto resp = simulate_half_car_exact(p, axles.axle1_m, axles.axle2_m, dtf,
                                              half_car_static_state(p, axles.axle1_m[0], axles.axle2_m[0]));
    accel = resp.body_accel_mps2();
    pitch_rate = resp.pitch_rate_radps();
  } else {
    accel = simulate_sprung_mass_exact(std::get<SprungMassParameters>(in.vehicle->parameters), axles.axle1_m, dtf,
                                       axles.axle1_m[0])
                .a_mps2;
  }
  std::size_t first = 0;
  while (travelled[first] < record_from) ++first;
  Pass pass;
  pass.vehicle_id = in.vehicle->vehicle_id;
  pass.model = in.vehicle->model();
  pass.start_utc = utc_at(c.start_utc_date, in.pass_index);
  std::vector<double> rec_accel, rec_rate, rec_speed;
  truth = {};
  truth.pass_id = pass.pass_id();
  truth.vehicle_id = pass.vehicle_id;
  truth.direction = in.direction > 0 ? TravelDirection::forward : TravelDirection::reverse;
  truth.wheelbase_m = wheelbase;
  for (std::size_t j = first; j < u.size(); j += kCampaignSubsteps) {
    pass.t_s.push_back(static_cast<double>(pass.t_s.size()) * dt);
    truth.route_chainage_m.push_back(u[j]);
    rec_accel.push_back(accel[j]);
    rec_speed.push_back(speeds[j]);
    if (half_car) rec_rate.push_back(pitch_rate[j]);
  }
  // Noise-free (the matrix's --snr inf diagnosis): the noise is drawn all the same and
  // dropped, so the rest of the campaign (speeds, GNSS errors, later passes) is the same
  // realisation as with noise and the two can be compared section by section.
  const auto measured = [&](const std::vector<double>& clean) {
    if (!std::isinf(c.snr_power_ratio)) return add_measurement_noise(clean, c.snr_power_ratio, rng);
    (void)add_measurement_noise(clean, 1.0, rng);
    return clean;
  };
  pass.accel_z_mps2 = measured(rec_accel);
  if (half_car) pass.pitch_rate_radps = measured(rec_rate);

  const auto fix_every =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(c.sample_rate_hz / c.gnss.rate_hz)));
  const std::size_t n_fix = (pass.t_s.size() + fix_every - 1) / fix_every;
  const double fix_dt = static_cast<double>(fix_every) * dt;
  const auto east = gnss_error_series(n_fix, c.gnss.kind, c.gnss.sigma_m, c.gnss.tau_s, fix_dt, rng);
  const auto north = gnss_error_series(n_fix, c.gnss.kind, c.gnss.sigma_m, c.gnss.tau_s, fix_dt, rng);
  std::normal_distribution<double> speed_error(0.0, c.gnss.speed_error_mps);
  for (std::size_t k = 0; k < n_fix; ++k) {
    const std::size_t i = k * fix_every;
    const GeoPoint p = in.route->point(truth.route_chainage_m[i]);
    const GeographicLib::LocalCartesian local(p.lat_deg, p.lon_deg, 0.0);
    double lat, lon, h;
    local.Reverse(east[k], north[k], 0.0, lat, lon, h);
    pass.fixes.push_back({i, lat, lon, std::max(0.0, rec_speed[i] + speed_error(rng))});
  }
  return pass;
}

template <typename E, std::size_t N>
E parse_named(std::string_view text, const std::array<E, N>& values, const char* what) {
  std::string names;
  for (E v : values) {
    if (to_string(v) == text) return v;
    names += (names.empty() ? "" : ", ") + std::string(to_string(v));
  }
  throw std::invalid_argument(std::string(what) + ": expected one of " + names + ", got '" + std::string(text) + "'");
}

}  // namespace

std::string_view to_string(SpeedMode m) {
  switch (m) {
    case SpeedMode::constant: return "constant";
    case SpeedMode::varying: return "varying";
    case SpeedMode::stop_and_go: return "stop_and_go";
  }
  return "?";
}
SpeedMode parse_speed_mode(std::string_view text) {
  return parse_named(text, std::array{SpeedMode::constant, SpeedMode::varying, SpeedMode::stop_and_go}, "speed mode");
}
std::string_view to_string(GnssErrorKind k) { return k == GnssErrorKind::white ? "white" : "gauss_markov"; }
GnssErrorKind parse_gnss_error_kind(std::string_view text) {
  return parse_named(text, std::array{GnssErrorKind::white, GnssErrorKind::gauss_markov}, "GNSS error kind");
}

void validate(const CampaignSpec& c) {
  const auto need = [&](bool ok, const char* field, const std::string& what) {
    if (!ok) throw std::invalid_argument("campaign " + c.campaign_id + ": " + field + ": " + what);
  };
  need(c.road_length_m >= 100.0, "road_length_m", "must be >= 100");
  need(!c.network || (c.second_road_length_m >= 50.0 && c.branch_road_length_m >= 50.0),
       "second_road_length_m/branch_road_length_m", "must be >= 50 with a network");
  need(c.section_length_m > 0, "section_length_m", "must be > 0");
  need(c.vehicles >= 1, "vehicles", "must be >= 1");
  need(c.passes_min >= 1 && c.passes_max >= c.passes_min, "passes_min/passes_max", "need 1 <= min <= max");
  need(c.reverse_probability >= 0 && c.reverse_probability <= 1, "reverse_probability", "must be in [0, 1]");
  need(c.speed_min_mps >= 1.0 && c.speed_max_mps >= c.speed_min_mps, "speed_min_mps/speed_max_mps",
       "need 1 <= min <= max");
  need(c.start_spread_m >= 0 && c.end_spread_m >= 0 &&
           c.start_spread_m + kCampaignRunUp_m + 10.0 <= kCampaignProfileMargin_m &&
           c.end_spread_m + 10.0 <= kCampaignProfileMargin_m,
       "start_spread_m/end_spread_m", "must be >= 0 and leave the run-up and a wheelbase inside the profile margin");
  need(c.start_fraction_max >= 0 && c.end_fraction_min <= 1 && c.start_fraction_max < c.end_fraction_min,
       "start_fraction_max/end_fraction_min", "need 0 <= start_fraction_max < end_fraction_min <= 1");
  need(c.sample_rate_hz >= 100 && c.sample_rate_hz <= 5000, "sample_rate_hz", "must be in [100, 5000] (fleet-pass/1)");
  need(c.snr_power_ratio > 0, "snr_power_ratio", "must be > 0");
  need(c.gnss.rate_hz > 0 && c.gnss.rate_hz <= c.sample_rate_hz, "gnss.rate_hz", "must be in (0, sample_rate_hz]");
  need(c.gnss.sigma_m >= 0 && c.gnss.tau_s >= 0 && c.gnss.speed_error_mps >= 0, "gnss", "sigma, tau, speed error >= 0");
}

const LaneTruth* Campaign::truth(std::string_view road_id, TravelDirection direction) const {
  for (const auto& t : truths)
    if (t.road_id == road_id && t.direction == direction) return &t;
  return nullptr;
}

Campaign generate_campaign(const CampaignSpec& c) {
  validate(c);
  Campaign out;
  out.spec = c;
  std::vector<GeneratedRoadSpec> specs{smooth_curved_road_spec("R1", c.origin, c.heading_deg, c.road_length_m, c.turn_deg)};
  specs[0].section_length_m = c.section_length_m;
  out.driven_roads = {"R1"};
  if (c.network) {
    const Pose junction = road_end(generate_road_network({specs[0]}).network.roads().front());
    specs.push_back(smooth_curved_road_spec("R2", junction.point, junction.azimuth_deg, c.second_road_length_m,
                                            -0.5 * c.turn_deg));
    specs.push_back(smooth_curved_road_spec("R3", junction.point, std::fmod(junction.azimuth_deg + 70.0 + 360.0, 360.0),
                                            c.branch_road_length_m, 20.0));
    for (auto& s : specs) s.section_length_m = c.section_length_m;
    out.driven_roads.push_back("R2");
    out.undriven_roads = {"R3"};
  }
  out.network = generate_road_network(specs);
  const RoadNetwork& net = out.network.network;
  const Route route(net, out.driven_roads);

  const RoadProfile fwd = lane_profile(c.road_class, route.length_m(), sub_seed(c.seed, 1));
  const RoadProfile rev = lane_profile(c.road_class, route.length_m(), sub_seed(c.seed, 2));
  double offset = 0.0;
  for (const auto& id : out.driven_roads) {
    const double len = net.find(id)->length_m();
    out.truths.push_back({id, TravelDirection::forward, slice(fwd, offset, len)});
    out.truths.push_back({id, TravelDirection::reverse, slice(rev, offset, len)});
    offset += len;
  }
  for (std::size_t k = 0; k < out.undriven_roads.size(); ++k) {
    const double len = net.find(out.undriven_roads[k])->length_m();
    out.truths.push_back({out.undriven_roads[k], TravelDirection::forward, lane_profile(c.road_class, len, sub_seed(c.seed, 3 + 2 * k))});
    out.truths.push_back({out.undriven_roads[k], TravelDirection::reverse, lane_profile(c.road_class, len, sub_seed(c.seed, 4 + 2 * k))});
  }

  std::mt19937_64 rng(sub_seed(c.seed, 0));
  out.vehicles = draw_fleet(c.family, c.vehicles, rng);
  // Drives interleaved over the day: every vehicle's first pass, then the second, ...
  std::vector<std::size_t> n_passes(out.vehicles.size());
  std::uniform_int_distribution<std::size_t> passes(c.passes_min, c.passes_max);
  for (auto& n : n_passes) n = passes(rng);
  std::bernoulli_distribution reverse(c.reverse_probability);
  std::size_t pass_index = 0;
  for (std::size_t k = 0; k < c.passes_max; ++k)
    for (std::size_t v = 0; v < out.vehicles.size(); ++v) {
      if (k >= n_passes[v]) continue;
      const int direction = reverse(rng) ? -1 : +1;
      const DriveInput in{&c, &route, direction > 0 ? &fwd : &rev, &out.vehicles[v], pass_index++, direction};
      out.pass_truths.emplace_back();
      out.passes.push_back(drive(in, rng, out.pass_truths.back()));
    }
  return out;
}

std::vector<ExpectedSection> expected_sections(const Campaign& campaign, std::size_t min_vehicles, double margin_m,
                                               double end_allowance_m) {
  const RoadNetwork& net = campaign.network.network;
  std::vector<ExpectedSection> out;
  // Per pass: the route-chainage ranges of the front and rear axles.
  struct Span {
    double lo, hi;
  };
  std::vector<std::array<Span, 2>> spans;
  for (const auto& t : campaign.pass_truths) {
    const auto [lo, hi] = std::minmax_element(t.route_chainage_m.begin(), t.route_chainage_m.end());
    const double rear = t.direction == TravelDirection::forward ? -t.wheelbase_m : t.wheelbase_m;
    spans.push_back({Span{*lo, *hi}, Span{*lo + rear, *hi + rear}});
  }
  double offset = 0.0;
  for (const auto& id : campaign.driven_roads) {
    const Road& road = *net.find(id);
    for (TravelDirection d : {TravelDirection::forward, TravelDirection::reverse})
      for (const Section& s : net.sections(road, d)) {
        const double from = offset + (s.at_road_start() ? std::min(end_allowance_m, s.end_m) : s.start_m - margin_m);
        const double to =
            offset + (s.at_road_end() ? std::max(s.start_m, road.length_m() - end_allowance_m) : s.end_m + margin_m);
        std::set<std::string> vehicles;
        std::size_t n = 0;
        for (std::size_t p = 0; p < spans.size(); ++p) {
          if (campaign.pass_truths[p].direction != d) continue;
          bool covers = true;
          for (const Span& a : spans[p]) covers = covers && a.lo <= from && a.hi >= to;
          if (!covers) continue;
          vehicles.insert(campaign.pass_truths[p].vehicle_id);
          ++n;
        }
        if (vehicles.size() >= min_vehicles) out.push_back({s.section_id, vehicles.size(), n});
      }
    offset += road.length_m();
  }
  return out;
}

std::string campaign_pass_file_name(const Pass& pass) {
  std::string t = pass.start_utc;
  std::replace(t.begin(), t.end(), ':', '-');
  return pass.vehicle_id + "_" + t + ".csv";
}

void write_campaign(const std::filesystem::path& dir, const Campaign& campaign) {
  namespace fs = std::filesystem;
  fs::create_directories(dir / "passes");
  fs::create_directories(dir / "truth");
  {
    std::ofstream o(dir / "roads.geojson");
    if (!o) throw std::runtime_error((dir / "roads.geojson").string() + ": cannot write");
    o << campaign.network.geojson.dump(1) << "\n";
  }
  for (const Pass& p : campaign.passes) write_pass_csv(dir / "passes" / campaign_pass_file_name(p), p);
  save_vehicles(dir / "truth" / "vehicles.yaml", campaign.vehicles);
  for (const LaneTruth& t : campaign.truths) {
    const fs::path path = dir / "truth" / ("profile_" + t.road_id + "_" + std::string(to_string(t.direction)) + ".csv");
    std::ofstream o(path);
    if (!o) throw std::runtime_error(path.string() + ": cannot write");
    o << "chainage_m,elevation_m\n";
    char line[64];
    for (std::size_t i = 0; i < t.profile.size(); ++i) {
      std::snprintf(line, sizeof line, "%.3f,%.9e\n", t.profile.chainage_m(i), t.profile.elevation_m[i]);
      o << line;
    }
  }
  const CampaignSpec& c = campaign.spec;
  YAML::Emitter y;
  y << YAML::BeginMap << YAML::Key << "campaign" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "campaign_id" << YAML::Value << c.campaign_id << YAML::Key << "seed" << YAML::Value << c.seed;
  y << YAML::Key << "road_class" << YAML::Value << to_string(c.road_class);
  y << YAML::Key << "road_length_m" << YAML::Value << c.road_length_m << YAML::Key << "turn_deg" << YAML::Value
    << c.turn_deg << YAML::Key << "network" << YAML::Value << c.network;
  y << YAML::Key << "family" << YAML::Value << std::string(to_string(c.family)) << YAML::Key << "vehicles"
    << YAML::Value << c.vehicles << YAML::Key << "passes" << YAML::Value << campaign.passes.size();
  y << YAML::Key << "speed_mode" << YAML::Value << std::string(to_string(c.speed_mode)) << YAML::Key
    << "speed_min_mps" << YAML::Value << c.speed_min_mps << YAML::Key << "speed_max_mps" << YAML::Value
    << c.speed_max_mps;
  y << YAML::Key << "sample_rate_hz" << YAML::Value << c.sample_rate_hz << YAML::Key << "snr_power_ratio"
    << YAML::Value << c.snr_power_ratio;
  y << YAML::Key << "gnss" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "kind" << YAML::Value
    << std::string(to_string(c.gnss.kind)) << YAML::Key << "sigma_m" << YAML::Value << c.gnss.sigma_m << YAML::Key
    << "tau_s" << YAML::Value << c.gnss.tau_s << YAML::Key << "rate_hz" << YAML::Value << c.gnss.rate_hz << YAML::Key
    << "speed_error_mps" << YAML::Value << c.gnss.speed_error_mps << YAML::EndMap;
  y << YAML::Key << "driven_roads" << YAML::Value << YAML::Flow << campaign.driven_roads;
  y << YAML::Key << "undriven_roads" << YAML::Value << YAML::Flow << campaign.undriven_roads;
  y << YAML::Key << "expected_sections" << YAML::Value << YAML::BeginSeq;
  for (const auto& e : expected_sections(campaign))
    y << YAML::Flow << YAML::BeginMap << YAML::Key << "section_id" << YAML::Value << e.section_id << YAML::Key
      << "vehicles" << YAML::Value << e.vehicles << YAML::Key << "passes" << YAML::Value << e.passes << YAML::EndMap;
  y << YAML::EndSeq << YAML::EndMap << YAML::EndMap;
  std::ofstream(dir / "truth" / "campaign.yaml") << y.c_str() << "\n";
}

}  // namespace roadfleet
