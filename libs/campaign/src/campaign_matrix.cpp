#include "roadfleet/campaign/campaign_matrix.h"
#include "roadfleet/yaml_file/yaml_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <stdexcept>

namespace roadfleet {
namespace {

class Reader {
 public:
  Reader(const YAML::Node& node, std::string source) : node_(node), source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::runtime_error(source_ + ": campaign_matrix." + key + ": " + what);
  }
  template <typename T>
  void scalar(const char* key, T& out) const {
    if (!node_[key]) return;
    try {
      out = node_[key].as<T>();
    } catch (const YAML::Exception&) {
      fail(key, "expected a number");
    }
  }
  void interval(const char* key, Interval& out) const {
    if (!node_[key]) return;
    const YAML::Node n = node_[key];
    try {
      if (n.IsSequence() && n.size() == 2) out = {n[0].as<double>(), n[1].as<double>()};
      else if (n.IsScalar()) out = {n.as<double>(), n.as<double>()};
      else fail(key, "expected [min, max]");
    } catch (const YAML::Exception&) {
      fail(key, "expected [min, max] numbers");
    }
    if (!(out.min <= out.max)) fail(key, "need min <= max");
  }
  std::vector<double> numbers(const char* key, std::vector<double> fallback) const {
    if (!node_[key]) return fallback;
    std::vector<double> out;
    try {
      for (const auto& v : node_[key]) out.push_back(v.as<double>());
    } catch (const YAML::Exception&) {
      fail(key, "expected a list of numbers");
    }
    if (out.empty()) fail(key, "empty list");
    return out;
  }
  template <typename E, typename Parse>
  std::vector<std::pair<E, double>> weights(const char* key, std::vector<std::pair<E, double>> fallback,
                                            Parse parse) const {
    if (!node_[key]) return fallback;
    if (!node_[key].IsMap()) fail(key, "expected a map of name: weight");
    std::vector<std::pair<E, double>> out;
    for (const auto& kv : node_[key]) {
      const auto name = kv.first.as<std::string>();
      double w = 0;
      try {
        w = kv.second.as<double>();
      } catch (const YAML::Exception&) {
        fail(std::string(key) + "." + name, "expected a weight");
      }
      if (!(w >= 0)) fail(std::string(key) + "." + name, "weight must be >= 0");
      try {
        if (w > 0) out.emplace_back(parse(name), w);
      } catch (const std::invalid_argument& e) {
        fail(key, e.what());
      }
    }
    if (out.empty()) fail(key, "no positive weight");
    return out;
  }
  std::vector<std::uint64_t> seeds(const char* key) const {
    std::vector<std::uint64_t> out;
    if (!node_[key]) return out;
    for (const auto& v : node_[key]) {
      const auto text = v.as<std::string>();
      const auto dash = text.find('-');
      try {
        if (dash == std::string::npos) {
          out.push_back(std::stoull(text));
        } else {
          const auto a = std::stoull(text.substr(0, dash)), b = std::stoull(text.substr(dash + 1));
          if (b < a) fail(key, "range '" + text + "' decreasing");
          for (auto s = a; s <= b; ++s) out.push_back(s);
        }
      } catch (const std::logic_error&) {
        fail(key, "expected an integer or 'a-b', got '" + text + "'");
      }
    }
    return out;
  }

 private:
  YAML::Node node_;
  std::string source_;
};

template <typename E>
E weighted(const std::vector<std::pair<E, double>>& choices, std::mt19937_64& rng) {
  std::vector<double> w;
  for (const auto& c : choices) w.push_back(c.second);
  return choices[std::discrete_distribution<std::size_t>(w.begin(), w.end())(rng)].first;
}

template <typename T>
T pick(const std::vector<T>& v, std::mt19937_64& rng) {
  return v[std::uniform_int_distribution<std::size_t>(0, v.size() - 1)(rng)];
}

double uniform(const Interval& r, std::mt19937_64& rng) {
  return r.min + (r.max - r.min) * std::uniform_real_distribution<double>(0.0, 1.0)(rng);
}
double log_uniform(const Interval& r, std::mt19937_64& rng) {
  if (!(r.min > 0)) return uniform(r, rng);
  return std::exp(uniform({std::log(r.min), std::log(r.max)}, rng));
}

}  // namespace

CampaignMatrixSpec load_campaign_matrix(const std::filesystem::path& path) {
  const std::string source = path.string();
  const YAML::Node root = load_yaml_file(path);
  const YAML::Node node = root["campaign_matrix"];
  if (!node || !node.IsMap()) throw std::runtime_error(source + ": expected a map 'campaign_matrix:'");
  reject_unknown_keys(node,
                      {"families", "vehicles", "passes_per_vehicle", "reverse_probability", "road_classes",
                       "road_length_m", "turn_deg", "network_probability", "second_road_length_m",
                       "branch_road_length_m", "section_length_m", "speed_modes", "speed_mps", "min_speed_band_mps",
                       "stop_and_go_speed_mps", "snr_power_ratios", "sample_rates_hz", "gnss_rates_hz",
                       "gauss_markov_probability", "gnss_sigma_m", "gnss_tau_s", "gnss_speed_error_mps",
                       "tuning_seeds", "heldout_seeds"},
                      source, "campaign_matrix");
  const Reader r(node, source);
  CampaignMatrixSpec m;
  m.families = r.weights("families", m.families, [](const std::string& s) { return parse_fleet_family(s); });
  r.interval("vehicles", m.vehicles);
  r.interval("passes_per_vehicle", m.passes_per_vehicle);
  r.scalar("reverse_probability", m.reverse_probability);
  if (node["road_classes"]) {
    m.road_classes.clear();
    for (const auto& v : node["road_classes"]) {
      try {
        m.road_classes.push_back(parse_iso8608_class(v.as<std::string>()));
      } catch (const std::exception& e) {
        r.fail("road_classes", e.what());
      }
    }
    if (m.road_classes.empty()) r.fail("road_classes", "empty list");
  }
  r.interval("road_length_m", m.road_length_m);
  r.interval("turn_deg", m.turn_deg);
  r.scalar("network_probability", m.network_probability);
  r.interval("second_road_length_m", m.second_road_length_m);
  r.scalar("branch_road_length_m", m.branch_road_length_m);
  r.scalar("section_length_m", m.section_length_m);
  m.speed_modes = r.weights("speed_modes", m.speed_modes, [](const std::string& s) { return parse_speed_mode(s); });
  r.interval("speed_mps", m.speed_mps);
  r.scalar("min_speed_band_mps", m.min_speed_band_mps);
  r.interval("stop_and_go_speed_mps", m.stop_and_go_speed_mps);
  m.snr_power_ratios = r.numbers("snr_power_ratios", m.snr_power_ratios);
  m.sample_rates_hz = r.numbers("sample_rates_hz", m.sample_rates_hz);
  m.gnss_rates_hz = r.numbers("gnss_rates_hz", m.gnss_rates_hz);
  r.scalar("gauss_markov_probability", m.gauss_markov_probability);
  r.interval("gnss_sigma_m", m.gnss_sigma_m);
  r.interval("gnss_tau_s", m.gnss_tau_s);
  r.scalar("gnss_speed_error_mps", m.gnss_speed_error_mps);
  m.tuning_seeds = r.seeds("tuning_seeds");
  m.heldout_seeds = r.seeds("heldout_seeds");
  if (m.vehicles.min < 1) r.fail("vehicles", "need >= 1");
  if (m.passes_per_vehicle.min < 1) r.fail("passes_per_vehicle", "need >= 1");
  if (m.speed_mps.max - m.speed_mps.min < m.min_speed_band_mps)
    r.fail("speed_mps", "narrower than min_speed_band_mps");
  for (auto p : {m.reverse_probability, m.network_probability, m.gauss_markov_probability})
    if (!(p >= 0 && p <= 1)) r.fail("*_probability", "probabilities must be in [0, 1]");
  const std::set<std::uint64_t> tune(m.tuning_seeds.begin(), m.tuning_seeds.end());
  for (auto s : m.heldout_seeds)
    if (tune.count(s)) r.fail("heldout_seeds", "seed " + std::to_string(s) + " is also a tuning seed");
  return m;
}

CampaignSpec draw_campaign(const CampaignMatrixSpec& m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  CampaignSpec c;
  c.campaign_id = "S" + std::to_string(seed);
  c.seed = seed;
  c.family = weighted(m.families, rng);
  c.vehicles = static_cast<std::size_t>(
      std::clamp(std::floor(log_uniform({m.vehicles.min, m.vehicles.max + 1}, rng)), m.vehicles.min, m.vehicles.max));
  c.passes_min = static_cast<std::size_t>(m.passes_per_vehicle.min);
  c.passes_max = static_cast<std::size_t>(m.passes_per_vehicle.max);
  c.reverse_probability = m.reverse_probability;
  c.road_class = pick(m.road_classes, rng);
  // Whole sections: a tail of a few metres would be judged on a stretch too short for an IRI.
  const auto whole_sections = [&](double length_m) {
    return std::max(1.0, std::round(length_m / m.section_length_m)) * m.section_length_m;
  };
  c.road_length_m = whole_sections(uniform(m.road_length_m, rng));
  c.turn_deg = uniform(m.turn_deg, rng);
  c.network = std::bernoulli_distribution(m.network_probability)(rng);
  c.second_road_length_m = whole_sections(uniform(m.second_road_length_m, rng));
  c.branch_road_length_m = m.branch_road_length_m;
  c.section_length_m = m.section_length_m;
  c.heading_deg = uniform({0, 360}, rng);
  c.speed_mode = weighted(m.speed_modes, rng);
  if (c.speed_mode == SpeedMode::stop_and_go) {
    c.speed_min_mps = m.stop_and_go_speed_mps.min;
    c.speed_max_mps = m.stop_and_go_speed_mps.max;
  } else {
    c.speed_min_mps = uniform({m.speed_mps.min, m.speed_mps.max - m.min_speed_band_mps}, rng);
    c.speed_max_mps = uniform({c.speed_min_mps + m.min_speed_band_mps, m.speed_mps.max}, rng);
  }
  c.snr_power_ratio = pick(m.snr_power_ratios, rng);
  c.sample_rate_hz = pick(m.sample_rates_hz, rng);
  c.gnss.rate_hz = pick(m.gnss_rates_hz, rng);
  c.gnss.kind = std::bernoulli_distribution(m.gauss_markov_probability)(rng) ? GnssErrorKind::gauss_markov
                                                                            : GnssErrorKind::white;
  c.gnss.sigma_m = log_uniform(m.gnss_sigma_m, rng);
  c.gnss.tau_s = c.gnss.kind == GnssErrorKind::white ? 0.0 : log_uniform(m.gnss_tau_s, rng);
  c.gnss.speed_error_mps = m.gnss_speed_error_mps;
  validate(c);
  return c;
}

}  // namespace roadfleet
