#pragma once
// The query protocol, fleet/queries -> fleet/query_replies (idl/roadfleet.idl Query and
// QueryReply; the IDL carries the status as a long): its one owner. The profile store
// and the fleet-solver answer, fleetctl asks; all of them use these names and statuses.
//
// Kinds, arguments, and the one service that answers each:
//   section   {section_id}                       profile store: latest revision (not found if unknown)
//   history   {section_id}                       profile store: every revision, oldest first (not found if unknown)
//   road      {road_id}                          profile store: latest of each section of the road
//   bbox      {min_lat,min_lon,max_lat,max_lon}  profile store: sections whose box intersects (degrees)
//   iri_above {iri_m_per_km}                     profile store: sections with IRI strictly above
//   sections  {}                                 profile store: latest of every section
//   vehicles  {} or {vehicle_id}                 profile store: calibrations (not found if the one asked is unknown)
//   resolve   {section_id}                       fleet-solver: solves the section now, replies with its profile;
//                                                sent on fleet/admin_queries (an admin command: with DDS
//                                                Security only role fleetctl-admin may write it)
// Unknown kinds are the profile store's (it replies bad request). Collections may be
// empty with status ok.
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "roadfleet.h"

namespace roadfleet::services {

/// QueryReply.status on the wire.
enum class QueryStatus : std::int32_t {
  kOk = 0,
  kBadRequest = 1,     ///< unknown kind, or an argument missing, unknown, given twice or malformed (error names it)
  kNotFound = 2,       ///< the section or vehicle asked for is not known
  kInternalError = 3,  ///< the answering service failed (store failure, solve failure)
};

/// "ok", "bad request", "not found", "internal error".
std::string_view to_string(QueryStatus status);
/// "2 (not found)": the wire value and its meaning (logs, test failures).
std::ostream& operator<<(std::ostream& os, QueryStatus status);

namespace query_kind {
inline constexpr std::string_view kSection = "section";
inline constexpr std::string_view kHistory = "history";
inline constexpr std::string_view kRoad = "road";
inline constexpr std::string_view kBbox = "bbox";
inline constexpr std::string_view kIriAbove = "iri_above";
inline constexpr std::string_view kSections = "sections";
inline constexpr std::string_view kVehicles = "vehicles";
inline constexpr std::string_view kResolve = "resolve";
}  // namespace query_kind

namespace query_arg {
inline constexpr std::string_view kSectionId = "section_id";
inline constexpr std::string_view kRoadId = "road_id";
inline constexpr std::string_view kMinLat = "min_lat";
inline constexpr std::string_view kMinLon = "min_lon";
inline constexpr std::string_view kMaxLat = "max_lat";
inline constexpr std::string_view kMaxLon = "max_lon";
inline constexpr std::string_view kIriMPerKm = "iri_m_per_km";
inline constexpr std::string_view kVehicleId = "vehicle_id";
}  // namespace query_arg

enum class QueryResponder { kProfileStore, kFleetSolver };

/// The service that answers `kind` (see the table above).
QueryResponder responder_of(std::string_view kind);

/// A query of `kind` with the arguments in order.
fleet::Query make_query(std::string client_id, std::string correlation_id, std::string_view kind,
                        const std::vector<std::pair<std::string, std::string>>& arguments);

/// The value of argument `name`, nullopt if absent (the first one if given twice).
std::optional<std::string> argument(const fleet::Query& query, std::string_view name);

/// A reply to `query` (its correlation and client ids) with the status and error text.
fleet::QueryReply make_reply(const fleet::Query& query, QueryStatus status = QueryStatus::kOk, std::string error = {});

void set_status(fleet::QueryReply& reply, QueryStatus status);
/// The reply's status (a value outside the enum stays as it came).
QueryStatus status_of(const fleet::QueryReply& reply);

}  // namespace roadfleet::services
