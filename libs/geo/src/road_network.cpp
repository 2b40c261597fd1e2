#include "roadfleet/geo/road_network.h"

#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/LocalCartesian.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <set>

namespace roadfleet {

namespace {
constexpr double kTailTolerance_m = 1e-3;
}

std::string_view to_string(TravelDirection d) { return d == TravelDirection::forward ? "fwd" : "rev"; }

std::optional<TravelDirection> parse_travel_direction(std::string_view s) {
  if (s == "fwd") return TravelDirection::forward;
  if (s == "rev") return TravelDirection::reverse;
  return std::nullopt;
}

std::size_t Road::section_count() const {
  const double s = length_m();
  if (s <= 0.0 || section_length_m <= 0.0) return 0;
  std::size_t n = static_cast<std::size_t>(std::floor(s / section_length_m));
  if (s - double(n) * section_length_m > kTailTolerance_m) ++n;
  return std::max<std::size_t>(n, 1);
}

std::string make_section_id(std::string_view road_id, TravelDirection d, std::size_t index) {
  std::string id(road_id);
  id += '/';
  id += to_string(d);
  id += '/';
  id += std::to_string(index);
  return id;
}

RoadNetwork::RoadNetwork(std::vector<Road> roads, const std::string& source) : roads_(std::move(roads)) {
  const auto& geod = GeographicLib::Geodesic::WGS84();
  std::set<std::string> ids;
  for (std::size_t r = 0; r < roads_.size(); ++r) {
    Road& road = roads_[r];
    const std::string where = source + ": feature " + std::to_string(r) + " (road_id '" + road.road_id + "'): ";
    if (road.road_id.empty()) throw RoadNetworkError(where + "road_id: expected a non-empty string");
    if (road.road_id.find('/') != std::string::npos)
      throw RoadNetworkError(where + "road_id: must not contain '/' (section id separator)");
    if (!ids.insert(road.road_id).second) throw RoadNetworkError(where + "road_id: duplicate road_id");
    if (road.vertices.size() < 2)
      throw RoadNetworkError(where + "geometry.coordinates: expected at least 2 vertices, got " +
                             std::to_string(road.vertices.size()));
    if (!(road.section_length_m > 0.0) || !std::isfinite(road.section_length_m))
      throw RoadNetworkError(where + "section_length_m: expected a positive number");
    road.chainage_m.assign(road.vertices.size(), 0.0);
    for (std::size_t i = 1; i < road.vertices.size(); ++i) {
      double s12 = 0.0;
      geod.Inverse(road.vertices[i - 1].lat_deg, road.vertices[i - 1].lon_deg, road.vertices[i].lat_deg,
                   road.vertices[i].lon_deg, s12);
      road.chainage_m[i] = road.chainage_m[i - 1] + s12;
    }
    if (!(road.length_m() > 0.0)) throw RoadNetworkError(where + "geometry.coordinates: road has zero length");
  }
}

const Road* RoadNetwork::find(std::string_view road_id) const {
  const std::size_t i = index_of(road_id);
  return i == npos ? nullptr : &roads_[i];
}

std::size_t RoadNetwork::index_of(std::string_view road_id) const {
  for (std::size_t i = 0; i < roads_.size(); ++i)
    if (roads_[i].road_id == road_id) return i;
  return npos;
}

std::vector<Section> RoadNetwork::sections(const Road& road, TravelDirection d) const {
  std::vector<Section> out;
  const std::size_t n = road.section_count();
  for (std::size_t k = 0; k < n; ++k) {
    Section s;
    s.section_id = make_section_id(road.road_id, d, k);
    s.road_id = road.road_id;
    s.direction = d;
    s.index = k;
    s.start_m = double(k) * road.section_length_m;
    s.end_m = k + 1 == n ? road.length_m() : double(k + 1) * road.section_length_m;
    s.road_length_m = road.length_m();
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<Section> RoadNetwork::all_sections() const {
  std::vector<Section> out;
  for (const Road& r : roads_)
    for (TravelDirection d : {TravelDirection::forward, TravelDirection::reverse}) {
      auto s = sections(r, d);
      out.insert(out.end(), s.begin(), s.end());
    }
  return out;
}

std::optional<Section> RoadNetwork::find_section(std::string_view id) const {
  const std::size_t p2 = id.rfind('/');
  if (p2 == std::string_view::npos || p2 == 0) return std::nullopt;
  const std::size_t p1 = id.rfind('/', p2 - 1);
  if (p1 == std::string_view::npos) return std::nullopt;
  const Road* road = find(id.substr(0, p1));
  const auto dir = parse_travel_direction(id.substr(p1 + 1, p2 - p1 - 1));
  const std::string_view idx = id.substr(p2 + 1);
  if (!road || !dir || idx.empty() || idx.size() > 9) return std::nullopt;
  std::size_t k = 0;
  for (char c : idx) {
    if (c < '0' || c > '9') return std::nullopt;
    k = k * 10 + std::size_t(c - '0');
  }
  if (idx.size() > 1 && idx[0] == '0') return std::nullopt;
  auto all = sections(*road, *dir);
  if (k >= all.size()) return std::nullopt;
  return all[k];
}

RoadNetwork parse_road_network(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object() || j.value("type", std::string()) != "FeatureCollection")
    throw RoadNetworkError(source + ": type: expected a GeoJSON FeatureCollection");
  if (!j.contains("features") || !j["features"].is_array())
    throw RoadNetworkError(source + ": features: expected an array");
  std::vector<Road> roads;
  const auto& features = j["features"];
  for (std::size_t i = 0; i < features.size(); ++i) {
    const auto& f = features[i];
    std::string where = source + ": feature " + std::to_string(i);
    if (!f.is_object() || f.value("type", std::string()) != "Feature")
      throw RoadNetworkError(where + ": type: expected a Feature");
    Road road;
    const nlohmann::json props = f.contains("properties") && f["properties"].is_object() ? f["properties"]
                                                                                         : nlohmann::json::object();
    if (!props.contains("road_id")) throw RoadNetworkError(where + ": properties.road_id: missing (required)");
    if (!props["road_id"].is_string() || props["road_id"].get<std::string>().empty())
      throw RoadNetworkError(where + ": properties.road_id: expected a non-empty string, got " + props["road_id"].dump());
    road.road_id = props["road_id"].get<std::string>();
    where += " (road_id '" + road.road_id + "')";
    if (props.contains("name")) {
      if (!props["name"].is_string()) throw RoadNetworkError(where + ": properties.name: expected a string");
      road.name = props["name"].get<std::string>();
    }
    if (props.contains("section_length_m")) {
      const auto& v = props["section_length_m"];
      if (!v.is_number() || !(v.get<double>() > 0.0))
        throw RoadNetworkError(where + ": properties.section_length_m: expected a positive number, got " + v.dump());
      road.section_length_m = v.get<double>();
    }
    road.properties = props;
    if (!f.contains("geometry") || !f["geometry"].is_object())
      throw RoadNetworkError(where + ": geometry: expected a LineString geometry");
    const auto& g = f["geometry"];
    const std::string gtype = g.value("type", std::string());
    if (gtype != "LineString")
      throw RoadNetworkError(where + ": geometry.type: expected LineString, got '" + gtype + "'");
    if (!g.contains("coordinates") || !g["coordinates"].is_array())
      throw RoadNetworkError(where + ": geometry.coordinates: expected an array of [lon, lat]");
    const auto& c = g["coordinates"];
    for (std::size_t k = 0; k < c.size(); ++k) {
      const auto& p = c[k];
      const std::string at = where + ": geometry.coordinates[" + std::to_string(k) + "]: ";
      if (!p.is_array() || p.size() < 2 || !p[0].is_number() || !p[1].is_number())
        throw RoadNetworkError(at + "expected [lon, lat] numbers, got " + p.dump());
      const double lon = p[0].get<double>(), lat = p[1].get<double>();
      if (!(lon >= -180.0 && lon <= 180.0)) throw RoadNetworkError(at + "longitude outside [-180, 180]: " + p.dump());
      if (!(lat >= -90.0 && lat <= 90.0)) throw RoadNetworkError(at + "latitude outside [-90, 90]: " + p.dump());
      road.vertices.push_back({lat, lon});
    }
    if (road.vertices.size() < 2)
      throw RoadNetworkError(where + ": geometry.coordinates: expected at least 2 vertices, got " +
                             std::to_string(road.vertices.size()));
    roads.push_back(std::move(road));
  }
  return RoadNetwork(std::move(roads), source);
}

RoadNetwork load_road_network(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw RoadNetworkError(path.string() + ": cannot be opened for reading");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw RoadNetworkError(path.string() + ": not valid JSON: " + e.what());
  }
  return parse_road_network(j, path.string());
}

namespace {

nlohmann::json coordinates(const std::vector<GeoPoint>& pts) {
  nlohmann::json c = nlohmann::json::array();
  for (const auto& p : pts) c.push_back({p.lon_deg, p.lat_deg});
  return c;
}

void write_json(const std::filesystem::path& path, const nlohmann::json& j) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) throw std::runtime_error(path.string() + ": cannot be opened for writing");
  out << j.dump(1) << "\n";
  if (!out) throw std::runtime_error(path.string() + ": write failed");
}

}  // namespace

nlohmann::json road_network_to_geojson(const RoadNetwork& net) {
  nlohmann::json fc{{"type", "FeatureCollection"}, {"features", nlohmann::json::array()}};
  for (const Road& r : net.roads()) {
    nlohmann::json props = r.properties.is_object() ? r.properties : nlohmann::json::object();
    props["road_id"] = r.road_id;
    if (!r.name.empty()) props["name"] = r.name;
    props["section_length_m"] = r.section_length_m;
    props["length_m"] = r.length_m();
    fc["features"].push_back({{"type", "Feature"},
                              {"properties", props},
                              {"geometry", {{"type", "LineString"}, {"coordinates", coordinates(r.vertices)}}}});
  }
  return fc;
}

void save_road_network(const std::filesystem::path& path, const RoadNetwork& net) {
  write_json(path, road_network_to_geojson(net));
}

GeoPoint point_at_chainage(const Road& road, double c) {
  const auto& ch = road.chainage_m;
  if (c <= 0.0) return road.vertices.front();
  if (c >= road.length_m()) return road.vertices.back();
  const std::size_t i = std::size_t(std::upper_bound(ch.begin(), ch.end(), c) - ch.begin()) - 1;
  const GeoPoint& a = road.vertices[i];
  const GeoPoint& b = road.vertices[i + 1];
  const auto& geod = GeographicLib::Geodesic::WGS84();
  double s12 = 0, azi1 = 0, azi2 = 0;
  geod.Inverse(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg, s12, azi1, azi2);
  GeoPoint p;
  geod.Direct(a.lat_deg, a.lon_deg, azi1, c - ch[i], p.lat_deg, p.lon_deg);
  return p;
}

std::vector<GeoPoint> road_polyline(const Road& road, double from_m, double to_m) {
  from_m = std::clamp(from_m, 0.0, road.length_m());
  to_m = std::clamp(to_m, from_m, road.length_m());
  std::vector<GeoPoint> pts{point_at_chainage(road, from_m)};
  for (std::size_t i = 0; i < road.vertices.size(); ++i)
    if (road.chainage_m[i] > from_m && road.chainage_m[i] < to_m) pts.push_back(road.vertices[i]);
  pts.push_back(point_at_chainage(road, to_m));
  return pts;
}

nlohmann::json sections_to_geojson(const RoadNetwork& net, const std::vector<SectionFeature>& sections) {
  nlohmann::json fc{{"type", "FeatureCollection"}, {"features", nlohmann::json::array()}};
  for (const auto& sf : sections) {
    const Section& s = sf.section;
    const Road* road = net.find(s.road_id);
    if (!road) throw RoadNetworkError("sections_to_geojson: section " + s.section_id + ": unknown road_id '" + s.road_id + "'");
    auto pts = road_polyline(*road, s.start_m, s.end_m);
    if (s.direction == TravelDirection::reverse) std::reverse(pts.begin(), pts.end());
    nlohmann::json props{{"section_id", s.section_id}, {"road_id", s.road_id},
                         {"direction", std::string(to_string(s.direction))},
                         {"index", s.index}, {"start_m", s.start_m}, {"end_m", s.end_m}};
    if (sf.properties.is_object())
      for (auto it = sf.properties.begin(); it != sf.properties.end(); ++it) props[it.key()] = it.value();
    fc["features"].push_back({{"type", "Feature"},
                              {"properties", props},
                              {"geometry", {{"type", "LineString"}, {"coordinates", coordinates(pts)}}}});
  }
  return fc;
}

void write_sections_geojson(const std::filesystem::path& path, const RoadNetwork& net,
                            const std::vector<SectionFeature>& sections) {
  write_json(path, sections_to_geojson(net, sections));
}

GeneratedRoadSpec smooth_curved_road_spec(std::string road_id, GeoPoint origin, double heading_deg, double length_m,
                                          double turn_deg) {
  GeneratedRoadSpec spec;
  spec.road_id = std::move(road_id);
  spec.origin = origin;
  spec.heading_deg = heading_deg;
  // Turn = k·(0.4 L) + 2 · k/2 · (0.1 L) = 0.5 k L.
  const double k = turn_deg * std::numbers::pi / 180.0 / (0.5 * length_m);
  spec.legs = {{0.2 * length_m, 0, 0}, {0.1 * length_m, 0, k}, {0.4 * length_m, k, k},
               {0.1 * length_m, k, 0}, {0.2 * length_m, 0, 0}};
  return spec;
}

GeneratedNetwork generate_road_network(const std::vector<GeneratedRoadSpec>& specs) {
  std::vector<Road> roads;
  for (const auto& spec : specs) {
    if (spec.legs.empty()) throw std::invalid_argument("generate_road_network " + spec.road_id + ": no legs");
    if (!(spec.vertex_spacing_m > 0.0))
      throw std::invalid_argument("generate_road_network " + spec.road_id + ": vertex_spacing_m must be > 0");
    GeographicLib::LocalCartesian lc(spec.origin.lat_deg, spec.origin.lon_deg, 0.0);
    Road road;
    road.road_id = spec.road_id;
    road.name = spec.name;
    road.section_length_m = spec.section_length_m;
    road.properties = {{"road_id", spec.road_id}, {"section_length_m", spec.section_length_m}};
    if (!spec.name.empty()) road.properties["name"] = spec.name;
    // Heading theta anticlockwise from east: theta = 90° - azimuth.
    double theta = (90.0 - spec.heading_deg) * std::numbers::pi / 180.0;
    double x = 0, y = 0, s_total = 0, next_vertex = 0;
    auto emit = [&](double px, double py) {
      GeoPoint p;
      double h = 0;
      lc.Reverse(px, py, 0.0, p.lat_deg, p.lon_deg, h);
      road.vertices.push_back(p);
    };
    emit(0, 0);
    next_vertex = spec.vertex_spacing_m;
    constexpr double kStep_m = 0.05;
    for (const auto& leg : spec.legs) {
      if (!(leg.length_m > 0.0)) throw std::invalid_argument("generate_road_network " + spec.road_id + ": leg length must be > 0");
      const std::size_t n = std::max<std::size_t>(1, std::size_t(std::ceil(leg.length_m / kStep_m)));
      const double ds = leg.length_m / double(n);
      for (std::size_t i = 0; i < n; ++i) {
        // Curvature linear in s; heading at the midpoint of the step (2nd order).
        const double u_mid = (double(i) + 0.5) / double(n);
        const double k_mid = leg.curvature_start_per_m + u_mid * (leg.curvature_end_per_m - leg.curvature_start_per_m);
        const double theta_mid = theta + 0.5 * k_mid * ds;
        x += ds * std::cos(theta_mid);
        y += ds * std::sin(theta_mid);
        theta += k_mid * ds;
        s_total += ds;
        if (s_total >= next_vertex - 1e-9) {
          emit(x, y);
          next_vertex += spec.vertex_spacing_m;
        }
      }
    }
    // Make sure the end point is a vertex.
    if (next_vertex - spec.vertex_spacing_m < s_total - 1e-6) emit(x, y);
    roads.push_back(std::move(road));
  }
  GeneratedNetwork g{RoadNetwork(std::move(roads), "generated"), {}};
  g.geojson = road_network_to_geojson(g.network);
  return g;
}

}  // namespace roadfleet
