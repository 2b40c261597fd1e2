#pragma once
// The profile store's answers to fleet/queries (no DDS here: a Query in, a QueryReply out).
// Kinds, arguments and statuses: services/common query_protocol.h (the protocol's owner);
// this answers every kind whose responder is the profile store. A store failure is
// QueryStatus::kInternalError with the error text.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "roadfleet.h"
#include "roadfleet/geo/road_network.h"
#include "roadfleet/services/query_protocol.h"
#include "roadfleet/store/profile_store.h"

namespace roadfleet::profile_store {

using services::QueryStatus;

/// Kinds answered by another service (the fleet-solver's "resolve"): the store stays silent.
bool answered_elsewhere(std::string_view kind);

/// Default of profile_store.max_reply_bytes: ~10 000 sections of 400 samples per reply.
inline constexpr std::size_t kDefaultMaxReplyBytes = 64u << 20;

/// Bytes a reply takes on the wire, roughly (its arrays and strings; what a DDS writer
/// and the client have to hold).
std::size_t reply_bytes(const fleet::QueryReply& reply);

/// Answers one query; std::nullopt for kinds answered elsewhere. Never throws: store
/// failures become QueryStatus::kInternalError with the error text. A reply larger than
/// `max_reply_bytes` (a huge bbox, `sections` of a large network) is not sent: status bad
/// request, naming its size and the limit (narrow the query).
std::optional<fleet::QueryReply> answer_query(const ProfileStore& store, const fleet::Query& query,
                                              std::size_t max_reply_bytes = kDefaultMaxReplyBytes);

/// Bounding box of a section's stretch of road (road_polyline between start and end), or
/// nullopt if the section is not in the network.
std::optional<LatLonBox> section_bbox(const RoadNetwork& network, std::string_view section_id);

}  // namespace roadfleet::profile_store
