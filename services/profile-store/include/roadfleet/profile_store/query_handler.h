#pragma once
// The profile store's answers to fleet/queries (no DDS here: a Query in, a QueryReply out).
//
// Kinds and arguments (idl/roadfleet.idl, Query):
//   section   {section_id}                          latest revision; 2 if unknown
//   history   {section_id}                          every revision, oldest first; 2 if unknown
//   road      {road_id}                             latest of each section of the road
//   bbox      {min_lat,min_lon,max_lat,max_lon}     sections whose box intersects (degrees)
//   iri_above {iri_m_per_km}                        sections with IRI strictly above
//   sections  {}                                    latest of every section
//   vehicles  {} or {vehicle_id}                    calibrations; 2 if the one asked is unknown
// Status: 0 ok, 1 bad request (error names the kind or argument), 2 not found, 3 internal
// error (store failure). Collections may be empty with status 0.
#include <optional>
#include <string>
#include <string_view>

#include "roadfleet.h"
#include "roadfleet/geo/road_network.h"
#include "roadfleet/store/profile_store.h"

namespace roadfleet::profile_store {

enum QueryStatus : int { kOk = 0, kBadRequest = 1, kNotFound = 2, kInternalError = 3 };

/// Kinds answered by another service (the fleet-solver's "resolve"): the store stays silent.
bool answered_elsewhere(std::string_view kind);

/// Answers one query; std::nullopt for kinds answered elsewhere. Never throws: store
/// failures become status 3 with the error text.
std::optional<fleet::QueryReply> answer_query(const ProfileStore& store, const fleet::Query& query);

/// Bounding box of a section's stretch of road (road_polyline between start and end), or
/// nullopt if the section is not in the network.
std::optional<LatLonBox> section_bbox(const RoadNetwork& network, std::string_view section_id);

}  // namespace roadfleet::profile_store
