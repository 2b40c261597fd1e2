#include "roadfleet/paper/keenahan2019.h"
#include "roadfleet/yaml_file/yaml_file.h"

#include <yaml-cpp/yaml.h>

#include <array>
#include <stdexcept>
#include <string>

namespace roadfleet {
namespace {

// A node with the file and dotted field path it came from, for error messages.
struct Field {
  YAML::Node node;
  std::string file;
  std::string path;

  [[noreturn]] void fail(const std::string& expected) const {
    std::string where = file;
    if (node && node.Mark().line >= 0) where += ":" + std::to_string(node.Mark().line + 1);
    throw std::runtime_error(where + ": " + path + ": expected " + expected);
  }
  Field operator[](const std::string& key) const {
    if (!node.IsMap()) fail("a mapping");
    const std::string sub = path.empty() ? key : path + "." + key;
    const YAML::Node child = node[key];
    if (!child) throw std::runtime_error(file + ": " + sub + ": missing");
    return {child, file, sub};
  }
  Field operator[](std::size_t i) const { return {node[i], file, path + "[" + std::to_string(i) + "]"}; }
  std::size_t size(std::size_t at_least) const {
    if (!node.IsSequence() || node.size() < at_least) fail("a list of at least " + std::to_string(at_least));
    return node.size();
  }
  double number() const {
    try {
      return node.as<double>();
    } catch (const YAML::Exception&) {
      fail("a number, got '" + node.as<std::string>("?") + "'");
    }
  }
};

SprungMassParameters sprung_mass(const Field& f) { return {f["m_kg"].number(), f["k_N_per_m"].number()}; }

// Table 1: the fields named as in the vehicle YAML (kHalfCarParameterNames).
HalfCarParameters half_car_named(const Field& f) {
  std::array<double, kHalfCarParameterCount> a{};
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = f[std::string(kHalfCarParameterNames[i])].number();
  return half_car_from_array(a);
}

// Table 4: the fields named by their symbols (the name up to '_': ms, Is, mu1, ...),
// the lever arms D1, D2 given apart.
HalfCarParameters half_car_by_symbol(const Field& f, double d1_m, double d2_m) {
  std::array<double, kHalfCarParameterCount> a{};
  for (std::size_t i = 0; i < 10; ++i) {
    const std::string_view name = kHalfCarParameterNames[i];
    a[i] = f[std::string(name.substr(0, name.find('_')))].number();
  }
  a[10] = d1_m, a[11] = d2_m;
  return half_car_from_array(a);
}

PaperRange range(const Field& f) {
  f.size(3);
  return {f[0].number(), f[1].number(), f[2].number()};
}

}  // namespace

Keenahan2019 load_keenahan2019(const std::filesystem::path& path) {
  const YAML::Node root = load_yaml_file(path);
  const Field y{root, path.string(), ""};
  Keenahan2019 p;
  p.newmark = {y["newmark"]["dt_s"].number(), y["newmark"]["gamma"].number(), y["newmark"]["beta"].number()};

  const Field road = y["road"];
  p.road.length_m = road["length_m"].number();
  try {
    p.road.iso8608_class = parse_iso8608_class(road["iso8608_class"].node.as<std::string>());
  } catch (const std::exception&) {
    road["iso8608_class"].fail("an ISO 8608 class letter A..H");
  }
  p.road.tyre_patch_moving_average_m = road["tyre_patch_moving_average_m"].number();

  p.figure3_sprung_mass = sprung_mass(y["sprung_mass_single"]);
  p.table1_half_car = half_car_named(y["half_car_table1"]);

  const Field t2 = y["sprung_mass_fleet_table2"];
  p.table2.initial_mean = sprung_mass(t2["initial_mean"]);
  const Field t2v = t2["vehicles"];
  for (std::size_t i = 0, n = t2v.size(1); i < n; ++i) {
    p.table2.vehicles.push_back(sprung_mass(t2v[i]));
    p.table2.paper_found_m_over_k_s2.push_back(t2v[i]["paper_found_m_over_k"].number());
  }

  const Field f7 = y["objective_contours_figure7"];
  p.figure7 = {sprung_mass(f7["true"]),    sprung_mass(f7["delta"]),   range(f7["m0_range_kg"]),
               range(f7["k0_range_N_per_m"]), sprung_mass(f7["point_A"]), sprung_mass(f7["point_B"])};

  const Field t4 = y["half_car_fleet_table4"];
  const Field iv = t4["initial_values"];
  p.table4.initial_values = half_car_by_symbol(iv, iv["D1"].number(), iv["D2"].number());
  const Field t4v = t4["vehicles"];
  for (std::size_t i = 0, n = t4v.size(1); i < n; ++i)
    p.table4.vehicles.push_back(half_car_by_symbol(t4v[i], p.table1_half_car.D1_m, p.table1_half_car.D2_m));

  p.cross_entropy_elite_fraction = y["cross_entropy"]["elite_fraction"].number();
  p.noise_snr_power_ratio = y["noise"]["paper_case_snr_power_ratio"].number();
  return p;
}

}  // namespace roadfleet
