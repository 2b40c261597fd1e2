#pragma once
// Road network (docs/formats.md): GeoJSON FeatureCollection of LineString roads ([lon, lat],
// RFC 7946), chainage along each road, and its sections.
//
// Chainage runs from the first vertex; the chainage of vertex i is the sum of the WGS84
// geodesic lengths (GeographicLib::Geodesic::WGS84()) of the segments before it.
//
// Sections: with L = section_length_m and road length S, section k covers road chainage
// [k·L, min((k+1)·L, S)) for k = 0 .. ceil(S/L)-1; the last one may be shorter (a tail
// shorter than 1 mm is dropped). Sections exist per direction, id
// `<road_id>/<fwd|rev>/<k>`. For BOTH directions k counts from chainage 0, so fwd/k and
// rev/k cover the same stretch of road, travelled in opposite senses; start_m < end_m
// always (road chainage, not distance travelled).
#include <cstddef>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace roadfleet {

struct GeoPoint {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
};

enum class TravelDirection { forward, reverse };
/// "fwd" / "rev" as in section ids.
std::string_view to_string(TravelDirection d);
std::optional<TravelDirection> parse_travel_direction(std::string_view s);

struct Road {
  std::string road_id;
  std::string name;
  double section_length_m = 100.0;
  std::vector<GeoPoint> vertices;
  std::vector<double> chainage_m;  ///< per vertex, geodesic, chainage_m[0] = 0
  nlohmann::json properties;       ///< all properties of the feature as read

  double length_m() const { return chainage_m.empty() ? 0.0 : chainage_m.back(); }
  /// Number of sections per direction: ceil(length / section_length), tail < 1 mm dropped.
  std::size_t section_count() const;
};

struct Section {
  std::string section_id;  ///< `<road_id>/<fwd|rev>/<index>`
  std::string road_id;
  TravelDirection direction = TravelDirection::forward;
  std::size_t index = 0;
  double start_m = 0.0;  ///< road chainage, start_m < end_m for both directions
  double end_m = 0.0;
  double road_length_m = 0.0;  ///< of its road: the first section starts at 0, the last ends here
  double length_m() const { return end_m - start_m; }
  bool at_road_start() const { return start_m <= 0.0; }
  bool at_road_end() const { return end_m >= road_length_m; }
};

std::string make_section_id(std::string_view road_id, TravelDirection d, std::size_t index);

/// Error in a road network file: what() names source, feature index and field.
class RoadNetworkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RoadNetwork {
 public:
  RoadNetwork() = default;
  /// Computes chainage for each road (vertices must be set) and checks ids; throws
  /// RoadNetworkError on duplicate/empty road_id, < 2 vertices, non-positive section length.
  explicit RoadNetwork(std::vector<Road> roads, const std::string& source_name = "roads");

  const std::vector<Road>& roads() const { return roads_; }
  const Road* find(std::string_view road_id) const;
  /// Index into roads(), or npos.
  std::size_t index_of(std::string_view road_id) const;
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);

  /// Sections of one road in one direction, index order.
  std::vector<Section> sections(const Road& road, TravelDirection d) const;
  /// Every section: roads in file order, fwd then rev, index order.
  std::vector<Section> all_sections() const;
  /// Parses a section id and looks it up; std::nullopt if the id is malformed/unknown.
  std::optional<Section> find_section(std::string_view section_id) const;

 private:
  std::vector<Road> roads_;
};

/// Parses a GeoJSON FeatureCollection. Errors (RoadNetworkError) read
/// `<source>: feature <i> (road_id '<id>'): <field>: <what was expected>`: not a
/// FeatureCollection, feature not a Feature, geometry not a LineString, fewer than 2
/// vertices, coordinates not [lon, lat] numbers in range, road_id missing/not a string/
/// empty/duplicate, section_length_m not a positive number.
RoadNetwork parse_road_network(const nlohmann::json& geojson, const std::string& source_name);
RoadNetwork load_road_network(const std::filesystem::path& path);

/// FeatureCollection of the roads (properties as read, plus road_id, name,
/// section_length_m and length_m).
nlohmann::json road_network_to_geojson(const RoadNetwork& net);
void save_road_network(const std::filesystem::path& path, const RoadNetwork& net);

/// Point on the road at chainage (clamped to [0, length]), geodesic interpolation
/// inside the segment.
GeoPoint point_at_chainage(const Road& road, double chainage_m);
/// Road geometry between two chainages (from < to): end points interpolated, the
/// vertices strictly between included, in vertex order.
std::vector<GeoPoint> road_polyline(const Road& road, double from_m, double to_m);

/// A section to draw, with the properties to attach (e.g. iri_m_per_km, n_passes).
struct SectionFeature {
  Section section;
  nlohmann::json properties = nlohmann::json::object();
};

/// FeatureCollection, one LineString per section, coordinates in direction of travel
/// (rev sections run from end_m to start_m). Properties: the given ones plus
/// section_id, road_id, direction, index, start_m, end_m (given ones win on clashes).
/// Throws RoadNetworkError if a section's road is not in `net`.
nlohmann::json sections_to_geojson(const RoadNetwork& net, const std::vector<SectionFeature>& sections);
void write_sections_geojson(const std::filesystem::path& path, const RoadNetwork& net,
                            const std::vector<SectionFeature>& sections);

/// One leg of a generated road: curvature varies linearly from curvature_start to
/// curvature_end over the leg (0 = straight, constant = circular arc, linear = clothoid
/// transition). Positive curvature turns left (anticlockwise seen from above).
struct RoadLeg {
  double length_m = 0.0;
  double curvature_start_per_m = 0.0;
  double curvature_end_per_m = 0.0;
};

struct GeneratedRoadSpec {
  std::string road_id = "R1";
  std::string name;
  GeoPoint origin{53.3, -6.22};
  double heading_deg = 0.0;  ///< initial azimuth, clockwise from north
  std::vector<RoadLeg> legs;
  double vertex_spacing_m = 5.0;
  double section_length_m = 100.0;
};

/// A smooth curved road of total length `length_m`: straight 20 %, clothoid in 10 %,
/// circular arc 40 % turning by `turn_deg` in total over the curve (left if positive),
/// clothoid out 10 %, straight 20 %.
GeneratedRoadSpec smooth_curved_road_spec(std::string road_id, GeoPoint origin, double heading_deg, double length_m,
                                          double turn_deg = 60.0);

struct GeneratedNetwork {
  RoadNetwork network;
  nlohmann::json geojson;
};

/// Builds the roads in a local tangent plane (GeographicLib::LocalCartesian at each
/// road's origin), vertices every vertex_spacing_m of arc length (and at the end),
/// converted to WGS84. The geodesic length of the result equals the sum of leg lengths
/// to within the chord error, R·θ³/24 per chord of angle θ (2 mm short for 1 km with
/// a 60° curve at 5 m spacing).
GeneratedNetwork generate_road_network(const std::vector<GeneratedRoadSpec>& specs);

}  // namespace roadfleet
