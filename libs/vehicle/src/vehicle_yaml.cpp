#include "roadfleet/vehicle/vehicle_yaml.h"
#include "roadfleet/yaml_file/yaml_file.h"

#include <fstream>
#include <stdexcept>

namespace roadfleet {

std::string_view to_string(VehicleModel m) { return m == VehicleModel::half_car ? "half_car" : "sprung_mass"; }

std::optional<VehicleModel> parse_vehicle_model(std::string_view s) {
  if (s == "half_car") return VehicleModel::half_car;
  if (s == "sprung_mass") return VehicleModel::sprung_mass;
  return std::nullopt;
}

namespace {

double number_field(const YAML::Node& params, std::string_view name, const std::string& context) {
  const YAML::Node v = params[std::string(name)];
  if (!v) throw std::runtime_error(context + ": parameters." + std::string(name) + " is missing");
  try {
    return v.as<double>();
  } catch (const YAML::Exception&) {
    throw std::runtime_error(context + ": parameters." + std::string(name) + " must be a number, got '" +
                             v.as<std::string>("?") + "'");
  }
}

}  // namespace

Vehicle vehicle_from_yaml(const YAML::Node& node, const std::string& context) {
  if (!node.IsMap()) throw std::runtime_error(context + ": expected a mapping with vehicle_id, model, parameters");
  Vehicle v;
  if (!node["vehicle_id"]) throw std::runtime_error(context + ": vehicle_id is missing");
  v.vehicle_id = node["vehicle_id"].as<std::string>();
  const std::string ctx = context + " (vehicle " + v.vehicle_id + ")";
  const std::string model_name = node["model"] ? node["model"].as<std::string>() : "";
  const auto model = parse_vehicle_model(model_name);
  if (!model) throw std::runtime_error(ctx + ": model must be half_car or sprung_mass, got '" + model_name + "'");
  const YAML::Node params = node["parameters"];
  if (!params || !params.IsMap()) throw std::runtime_error(ctx + ": parameters mapping is missing");
  try {
    if (*model == VehicleModel::half_car) {
      std::array<double, kHalfCarParameterCount> a{};
      for (std::size_t i = 0; i < a.size(); ++i) a[i] = number_field(params, kHalfCarParameterNames[i], ctx);
      HalfCarParameters p = half_car_from_array(a);
      validate(p);
      v.parameters = p;
    } else {
      SprungMassParameters p{number_field(params, "m_kg", ctx), number_field(params, "k_N_per_m", ctx)};
      validate(p);
      v.parameters = p;
    }
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(ctx + ": parameters." + e.what());
  }
  return v;
}

YAML::Node vehicle_to_yaml(const Vehicle& v) {
  YAML::Node n;
  n["vehicle_id"] = v.vehicle_id;
  n["model"] = std::string(to_string(v.model()));
  YAML::Node p;
  if (const auto* h = std::get_if<HalfCarParameters>(&v.parameters)) {
    const auto a = to_array(*h);
    for (std::size_t i = 0; i < a.size(); ++i) p[std::string(kHalfCarParameterNames[i])] = a[i];
  } else {
    const auto& s = std::get<SprungMassParameters>(v.parameters);
    p["m_kg"] = s.m_kg;
    p["k_N_per_m"] = s.k_N_per_m;
  }
  n["parameters"] = p;
  return n;
}

std::vector<Vehicle> load_vehicles(const std::filesystem::path& path) {
  const YAML::Node root = load_yaml_file(path);
  std::vector<Vehicle> out;
  if (root["vehicles"]) {
    const YAML::Node list = root["vehicles"];
    if (!list.IsSequence()) throw std::runtime_error(path.string() + ": vehicles must be a list");
    for (std::size_t i = 0; i < list.size(); ++i)
      out.push_back(vehicle_from_yaml(list[i], path.string() + ": vehicles[" + std::to_string(i) + "]"));
  } else {
    out.push_back(vehicle_from_yaml(root, path.string()));
  }
  return out;
}

void save_vehicles(const std::filesystem::path& path, const std::vector<Vehicle>& vehicles) {
  YAML::Node root;
  for (const auto& v : vehicles) root["vehicles"].push_back(vehicle_to_yaml(v));
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path.string() + ": cannot open for writing");
  out << root << "\n";
}

}  // namespace roadfleet
