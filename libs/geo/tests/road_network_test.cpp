#include <gtest/gtest.h>

#include <unistd.h>

#include <GeographicLib/Geodesic.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "roadfleet/geo/road_network.h"

namespace roadfleet {
namespace {

using nlohmann::json;

json line_feature(json props, json coords) {
  return {{"type", "Feature"}, {"properties", props}, {"geometry", {{"type", "LineString"}, {"coordinates", coords}}}};
}

json collection(std::vector<json> features) { return {{"type", "FeatureCollection"}, {"features", features}}; }

void expect_load_error(const json& j, const std::string& expect) {
  try {
    parse_road_network(j, "roads.geojson");
    ADD_FAILURE() << "no error, expected: " << expect;
  } catch (const RoadNetworkError& e) {
    EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
  }
}

TEST(RoadNetwork, LoadErrors) {
  const json ok = line_feature({{"road_id", "A"}}, {{-6.0, 53.0}, {-6.0, 53.01}});
  expect_load_error(json{{"type", "Feature"}}, "roads.geojson: type: expected a GeoJSON FeatureCollection");
  expect_load_error(json{{"type", "FeatureCollection"}}, "features: expected an array");
  expect_load_error(collection({ok, line_feature({{"name", "x"}}, {{-6.0, 53.0}, {-6.0, 53.01}})}),
                    "feature 1: properties.road_id: missing");
  expect_load_error(collection({line_feature({{"road_id", 7}}, {{-6.0, 53.0}, {-6.0, 53.01}})}),
                    "feature 0: properties.road_id: expected a non-empty string, got 7");
  json point = ok;
  point["geometry"] = {{"type", "Point"}, {"coordinates", {-6.0, 53.0}}};
  point["properties"]["road_id"] = "P";
  expect_load_error(collection({ok, point}), "feature 1 (road_id 'P'): geometry.type: expected LineString, got 'Point'");
  expect_load_error(collection({line_feature({{"road_id", "B"}}, {{-6.0, 53.0}})}),
                    "feature 0 (road_id 'B'): geometry.coordinates: expected at least 2 vertices, got 1");
  expect_load_error(collection({ok, ok}), "feature 1 (road_id 'A'): road_id: duplicate road_id");
  expect_load_error(collection({line_feature({{"road_id", "C"}}, {{-6.0, 53.0}, {"x", 53.01}})}),
                    "feature 0 (road_id 'C'): geometry.coordinates[1]: expected [lon, lat] numbers");
  expect_load_error(collection({line_feature({{"road_id", "C"}}, {{-6.0, 53.0}, {-6.0, 93.01}})}),
                    "geometry.coordinates[1]: latitude outside [-90, 90]");
  expect_load_error(collection({line_feature({{"road_id", "D"}, {"section_length_m", -5}}, {{-6.0, 53.0}, {-6.0, 53.01}})}),
                    "feature 0 (road_id 'D'): properties.section_length_m: expected a positive number, got -5");
  expect_load_error(collection({line_feature({{"road_id", "E/1"}}, {{-6.0, 53.0}, {-6.0, 53.01}})}), "must not contain '/'");
  // From a file: JSON syntax error names the file.
  const auto path = std::filesystem::temp_directory_path() / ("rf_roads_" + std::to_string(::getpid()) + ".geojson");
  { std::ofstream(path) << "{ not json"; }
  try {
    load_road_network(path);
    ADD_FAILURE();
  } catch (const RoadNetworkError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string() + ": not valid JSON"), std::string::npos);
  }
  std::filesystem::remove(path);
}

TEST(RoadNetwork, GeodesicChainageOfNorthSouthLine) {
  // 1 km along the meridian from 53° N, by the meridian radius of curvature
  // M = a(1-e²)/(1-e² sin²φ)^{3/2} (independent of GeographicLib), 11 vertices.
  const double a = 6378137.0, f = 1 / 298.257223563, e2 = f * (2 - f);
  const double phi = 53.0 * std::numbers::pi / 180;
  const double M = a * (1 - e2) / std::pow(1 - e2 * std::sin(phi) * std::sin(phi), 1.5);
  const double dlat_deg = 1000.0 / M * 180 / std::numbers::pi;
  json coords = json::array();
  for (int i = 0; i <= 10; ++i) coords.push_back({-6.0, 53.0 + dlat_deg * i / 10.0});
  const RoadNetwork net = parse_road_network(collection({line_feature({{"road_id", "NS"}, {"name", "North"}}, coords)}), "m");
  const Road& r = net.roads().at(0);
  EXPECT_EQ(r.name, "North");
  EXPECT_DOUBLE_EQ(r.section_length_m, 100.0);  // default
  EXPECT_NEAR(r.length_m(), 1000.0, 0.01);
  EXPECT_NEAR(r.chainage_m[5], 500.0, 0.01);
  EXPECT_EQ(r.chainage_m[0], 0.0);
  // 1 km along the parallel is ~ 1 km too (N = a / sqrt(1 - e² sin²φ), radius cos φ · N).
  const double N = a / std::sqrt(1 - e2 * std::sin(phi) * std::sin(phi));
  const double dlon_deg = 1000.0 / (N * std::cos(phi)) * 180 / std::numbers::pi;
  const RoadNetwork ew = parse_road_network(
      collection({line_feature({{"road_id", "EW"}}, {{-6.0, 53.0}, {-6.0 + dlon_deg, 53.0}})}), "m");
  EXPECT_NEAR(ew.roads()[0].length_m(), 1000.0, 0.01);  // geodesic is slightly shorter than the parallel arc
  EXPECT_LT(ew.roads()[0].length_m(), 1000.0);
}

TEST(RoadNetwork, SectionIdsAndBounds) {
  const auto g = generate_road_network({smooth_curved_road_spec("R7", {53.3, -6.22}, 45.0, 1234.5)});
  const RoadNetwork& net = g.network;
  const Road& r = net.roads()[0];
  EXPECT_NEAR(r.length_m(), 1234.5, 0.01);
  EXPECT_EQ(r.section_count(), 13u);
  const auto fwd = net.sections(r, TravelDirection::forward);
  const auto rev = net.sections(r, TravelDirection::reverse);
  ASSERT_EQ(fwd.size(), 13u);
  ASSERT_EQ(rev.size(), 13u);
  EXPECT_EQ(fwd[0].section_id, "R7/fwd/0");
  EXPECT_EQ(rev[12].section_id, "R7/rev/12");
  for (std::size_t k = 0; k < 13; ++k) {
    EXPECT_DOUBLE_EQ(fwd[k].start_m, 100.0 * k);
    EXPECT_DOUBLE_EQ(rev[k].start_m, fwd[k].start_m);  // same stretch both ways
    EXPECT_DOUBLE_EQ(rev[k].end_m, fwd[k].end_m);
    EXPECT_EQ(fwd[k].index, k);
  }
  EXPECT_NEAR(fwd[12].end_m, r.length_m(), 1e-9);
  EXPECT_NEAR(fwd[12].length_m(), 34.5, 0.01);  // last one shorter
  EXPECT_EQ(net.all_sections().size(), 26u);
  const auto s = net.find_section("R7/rev/3");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->direction, TravelDirection::reverse);
  EXPECT_DOUBLE_EQ(s->start_m, 300.0);
  EXPECT_FALSE(net.find_section("R7/rev/13"));
  EXPECT_FALSE(net.find_section("R7/up/3"));
  EXPECT_FALSE(net.find_section("R8/fwd/0"));
  EXPECT_FALSE(net.find_section("R7/fwd/03"));

  // Exact multiple: no empty tail section.
  const auto g2 = generate_road_network({smooth_curved_road_spec("X", {10.0, 20.0}, 0.0, 1000.0)});
  EXPECT_NEAR(g2.network.roads()[0].length_m(), 1000.0, 0.01);  // chords of the arc: 2 mm short
  EXPECT_EQ(g2.network.roads()[0].section_count(), 10u);
}

TEST(RoadNetwork, GeneratedGeometryAndJsonRoundTrip) {
  // A 90° curve: the end heading differs from the start heading by 90°.
  const auto g = generate_road_network({smooth_curved_road_spec("C", {53.3, -6.22}, 0.0, 2000.0, 90.0)});
  const Road& r = g.network.roads()[0];
  const auto& geod = GeographicLib::Geodesic::WGS84();
  double s12, azi1, azi2, azi3, azi4;
  geod.Inverse(r.vertices[0].lat_deg, r.vertices[0].lon_deg, r.vertices[1].lat_deg, r.vertices[1].lon_deg, s12, azi1, azi2);
  const std::size_t n = r.vertices.size();
  geod.Inverse(r.vertices[n - 2].lat_deg, r.vertices[n - 2].lon_deg, r.vertices[n - 1].lat_deg, r.vertices[n - 1].lon_deg,
               s12, azi3, azi4);
  EXPECT_NEAR(azi1, 0.0, 0.01);
  EXPECT_NEAR(azi4, -90.0, 0.05);  // left turn from north to west
  EXPECT_NEAR(r.length_m(), 2000.0, 0.01);
  // Round trip through GeoJSON text.
  const RoadNetwork back = parse_road_network(json::parse(g.geojson.dump()), "rt");
  EXPECT_NEAR(back.roads()[0].length_m(), r.length_m(), 1e-6);
  EXPECT_EQ(back.roads()[0].vertices.size(), n);
  // point_at_chainage lies on the road: geodesic from vertex 0 along the first straight.
  const GeoPoint p = point_at_chainage(r, 123.0);
  geod.Inverse(r.vertices[0].lat_deg, r.vertices[0].lon_deg, p.lat_deg, p.lon_deg, s12);
  EXPECT_NEAR(s12, 123.0, 1e-3);
}

TEST(RoadNetwork, SectionsGeoJson) {
  const auto g = generate_road_network({smooth_curved_road_spec("R", {53.3, -6.22}, 90.0, 250.0)});
  const auto secs = g.network.all_sections();
  std::vector<SectionFeature> feats;
  for (const auto& s : secs) feats.push_back({s, {{"iri_m_per_km", 2.5}, {"n_passes", 3}}});
  const json fc = sections_to_geojson(g.network, feats);
  ASSERT_EQ(fc["features"].size(), 6u);
  const json& f0 = fc["features"][0];
  EXPECT_EQ(f0["properties"]["section_id"], "R/fwd/0");
  EXPECT_EQ(f0["properties"]["iri_m_per_km"], 2.5);
  EXPECT_EQ(f0["properties"]["direction"], "fwd");
  EXPECT_EQ(f0["geometry"]["type"], "LineString");
  const json& r0 = fc["features"][3];
  EXPECT_EQ(r0["properties"]["section_id"], "R/rev/0");
  // rev runs in travel direction: its first coordinate is fwd's last.
  EXPECT_EQ(r0["geometry"]["coordinates"].front(), f0["geometry"]["coordinates"].back());
  EXPECT_EQ(r0["geometry"]["coordinates"].back(), f0["geometry"]["coordinates"].front());
  // Consecutive fwd sections join.
  EXPECT_EQ(fc["features"][1]["geometry"]["coordinates"].front(), f0["geometry"]["coordinates"].back());
  const auto& c = f0["geometry"]["coordinates"];
  const auto& geod = GeographicLib::Geodesic::WGS84();
  double len = 0;
  for (std::size_t i = 1; i < c.size(); ++i) {
    double s12;
    geod.Inverse(c[i - 1][1].get<double>(), c[i - 1][0].get<double>(), c[i][1].get<double>(), c[i][0].get<double>(), s12);
    len += s12;
  }
  EXPECT_NEAR(len, 100.0, 1e-3);
  std::vector<SectionFeature> bad{{Section{"Z/fwd/0", "Z", TravelDirection::forward, 0, 0, 10}, {}}};
  EXPECT_THROW(sections_to_geojson(g.network, bad), RoadNetworkError);
}

}  // namespace
}  // namespace roadfleet
