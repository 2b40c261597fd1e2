#include "roadfleet/profile_store/query_handler.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "roadfleet/services/store_records.h"

namespace roadfleet::profile_store {
namespace {
namespace kind = services::query_kind;
namespace arg = services::query_arg;

struct BadRequest {
  std::string message;
};

// A client's text as echoed in an error: at most 64 characters (it may be megabytes).
std::string shown(std::string_view text) {
  return text.size() <= 64 ? std::string(text) : std::string(text.substr(0, 64)) + "...";
}

// Arguments by name; rejects duplicates and names the kind does not take.
std::map<std::string, std::string, std::less<>> arguments(const fleet::Query& q,
                                                         std::initializer_list<std::string_view> allowed) {
  const std::set<std::string_view> ok(allowed.begin(), allowed.end());
  std::map<std::string, std::string, std::less<>> out;
  for (const auto& a : q.arguments()) {
    if (!ok.count(a.name())) {
      std::string list;
      for (const auto n : allowed) list += (list.empty() ? "" : ", ") + std::string(n);
      throw BadRequest{"argument '" + shown(a.name()) + "': unknown for kind '" + shown(q.kind()) + "' (expected " +
                       (list.empty() ? std::string("none") : list) + ")"};
    }
    if (!out.emplace(a.name(), a.value()).second) throw BadRequest{"argument '" + shown(a.name()) + "': given twice"};
  }
  return out;
}

using Arguments = std::map<std::string, std::string, std::less<>>;

std::string required(const Arguments& args, std::string_view name) {
  const auto it = args.find(name);
  if (it == args.end()) throw BadRequest{"argument '" + std::string(name) + "': missing"};
  if (it->second.empty()) throw BadRequest{"argument '" + std::string(name) + "': empty"};
  return it->second;
}

double number(const Arguments& args, std::string_view name) {
  const std::string text = required(args, name);
  std::size_t used = 0;
  double v = NAN;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v))
    throw BadRequest{"argument '" + std::string(name) + "': not a number ('" + shown(text) + "')"};
  return v;
}

void set_profiles(fleet::QueryReply& reply, const std::vector<SectionProfileRecord>& records) {
  std::vector<fleet::SectionProfile> v;
  v.reserve(records.size());
  for (const auto& r : records) v.push_back(services::to_dds(r));
  reply.profiles(std::move(v));
}

}  // namespace

bool answered_elsewhere(std::string_view k) {
  return services::responder_of(k) != services::QueryResponder::kProfileStore;
}

std::size_t reply_bytes(const fleet::QueryReply& r) {
  std::size_t n = 64 + r.error().size();
  for (const auto& p : r.profiles()) {
    n += 160 + p.section_id().size() + p.road_id().size() + 8 * (p.elevations_m().size() + p.pass_spread_m().size());
    for (const auto& v : p.vehicle_ids()) n += 8 + v.size();
  }
  for (const auto& c : r.calibrations()) {
    n += 64 + c.vehicle_id().size() + 8 * c.parameters().size();
    for (const auto& name : c.parameter_names()) n += 8 + name.size();
  }
  return n;
}

std::optional<fleet::QueryReply> answer_query(const ProfileStore& store, const fleet::Query& q,
                                              std::size_t max_reply_bytes) {
  if (answered_elsewhere(q.kind())) return std::nullopt;
  fleet::QueryReply reply = services::make_reply(q);
  const std::string& k = q.kind();
  try {
    if (k == kind::kSection || k == kind::kHistory) {
      const auto id = required(arguments(q, {arg::kSectionId}), arg::kSectionId);
      if (k == kind::kSection) {
        if (auto r = store.section(id)) set_profiles(reply, {*r});
      } else {
        set_profiles(reply, store.history(id));
      }
      if (reply.profiles().empty()) {
        services::set_status(reply, QueryStatus::kNotFound);
        reply.error("section '" + shown(id) + "': not stored");
      }
    } else if (k == kind::kRoad) {
      set_profiles(reply, store.sections_by_road(required(arguments(q, {arg::kRoadId}), arg::kRoadId)));
    } else if (k == kind::kBbox) {
      const auto args = arguments(q, {arg::kMinLat, arg::kMinLon, arg::kMaxLat, arg::kMaxLon});
      const LatLonBox b{number(args, arg::kMinLat), number(args, arg::kMinLon), number(args, arg::kMaxLat),
                        number(args, arg::kMaxLon)};
      if (b.min_lat_deg < -90 || b.max_lat_deg > 90 || b.min_lat_deg > b.max_lat_deg)
        throw BadRequest{"argument 'min_lat'/'max_lat': need -90 <= min_lat <= max_lat <= 90"};
      if (b.min_lon_deg < -180 || b.max_lon_deg > 180 || b.min_lon_deg > b.max_lon_deg)
        throw BadRequest{"argument 'min_lon'/'max_lon': need -180 <= min_lon <= max_lon <= 180"};
      set_profiles(reply, store.sections_in_bbox(b));
    } else if (k == kind::kIriAbove) {
      set_profiles(reply, store.sections_iri_above(number(arguments(q, {arg::kIriMPerKm}), arg::kIriMPerKm)));
    } else if (k == kind::kSections) {
      arguments(q, {});
      set_profiles(reply, store.sections());
    } else if (k == kind::kVehicles) {
      const auto args = arguments(q, {arg::kVehicleId});
      std::vector<fleet::VehicleCalibration> v;
      if (args.count(arg::kVehicleId)) {
        const auto id = required(args, arg::kVehicleId);
        if (auto c = store.calibration(id)) {
          v.push_back(services::to_dds(*c));
        } else {
          services::set_status(reply, QueryStatus::kNotFound);
          reply.error("vehicle '" + shown(id) + "': no calibration stored");
        }
      } else {
        for (const auto& c : store.calibrations()) v.push_back(services::to_dds(c));
      }
      reply.calibrations(std::move(v));
    } else {
      throw BadRequest{"kind: unknown '" + shown(k) +
                       "' (expected section, history, road, bbox, iri_above, sections, vehicles)"};
    }
    if (const std::size_t bytes = reply_bytes(reply); bytes > max_reply_bytes)
      throw BadRequest{"reply: " + std::to_string(reply.profiles().size()) + " profiles, " +
                       std::to_string(reply.calibrations().size()) + " calibrations, " + std::to_string(bytes) +
                       " bytes, above profile_store.max_reply_bytes " + std::to_string(max_reply_bytes) +
                       " (narrow the query: bbox, road, section)"};
  } catch (const BadRequest& e) {
    services::set_status(reply, QueryStatus::kBadRequest);
    reply.error(e.message);
    reply.profiles({});
    reply.calibrations({});
  } catch (const std::exception& e) {
    services::set_status(reply, QueryStatus::kInternalError);
    reply.error(std::string("store: ") + e.what());
    reply.profiles({});
    reply.calibrations({});
  }
  return reply;
}

std::optional<LatLonBox> section_bbox(const RoadNetwork& network, std::string_view section_id) {
  const auto s = network.find_section(section_id);
  if (!s) return std::nullopt;
  const Road* road = network.find(s->road_id);
  if (!road) return std::nullopt;
  const auto pts = road_polyline(*road, s->start_m, s->end_m);
  if (pts.empty()) return std::nullopt;
  LatLonBox b{pts[0].lat_deg, pts[0].lon_deg, pts[0].lat_deg, pts[0].lon_deg};
  for (const auto& p : pts) {
    b.min_lat_deg = std::min(b.min_lat_deg, p.lat_deg);
    b.max_lat_deg = std::max(b.max_lat_deg, p.lat_deg);
    b.min_lon_deg = std::min(b.min_lon_deg, p.lon_deg);
    b.max_lon_deg = std::max(b.max_lon_deg, p.lon_deg);
  }
  return b;
}

}  // namespace roadfleet::profile_store
