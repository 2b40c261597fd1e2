// The query protocol's one owner: wire statuses, who answers which kind, replies that
// carry the query's ids.
#include <gtest/gtest.h>

#include "roadfleet/services/query_protocol.h"

using namespace roadfleet::services;

TEST(QueryProtocol, StatusesKeepTheirWireValues) {
  // idl/roadfleet.idl QueryReply.status: 0 ok, 1 bad request, 2 not found, 3 internal error.
  EXPECT_EQ(static_cast<int>(QueryStatus::kOk), 0);
  EXPECT_EQ(static_cast<int>(QueryStatus::kBadRequest), 1);
  EXPECT_EQ(static_cast<int>(QueryStatus::kNotFound), 2);
  EXPECT_EQ(static_cast<int>(QueryStatus::kInternalError), 3);
  EXPECT_EQ(to_string(QueryStatus::kNotFound), "not found");
  EXPECT_EQ(to_string(static_cast<QueryStatus>(9)), "unknown status");
}

TEST(QueryProtocol, OnlyResolveIsTheSolvers) {
  EXPECT_EQ(responder_of(query_kind::kResolve), QueryResponder::kFleetSolver);
  for (auto k : {query_kind::kSection, query_kind::kHistory, query_kind::kRoad, query_kind::kBbox,
                 query_kind::kIriAbove, query_kind::kSections, query_kind::kVehicles, std::string_view("nonsense")})
    EXPECT_EQ(responder_of(k), QueryResponder::kProfileStore) << k;
}

TEST(QueryProtocol, RepliesCarryTheQueryIdsAndStatus) {
  const auto q = make_query("fleetctl-7", "c-42", query_kind::kSection,
                            {{std::string(query_arg::kSectionId), "R1/fwd/3"}, {"section_id", "again"}});
  EXPECT_EQ(q.kind(), "section");
  ASSERT_EQ(q.arguments().size(), 2u);
  EXPECT_EQ(argument(q, query_arg::kSectionId), "R1/fwd/3");
  EXPECT_EQ(argument(q, query_arg::kRoadId), std::nullopt);

  const auto r = make_reply(q, QueryStatus::kNotFound, "section 'R1/fwd/3': not stored");
  EXPECT_EQ(r.correlation_id(), "c-42");
  EXPECT_EQ(r.client_id(), "fleetctl-7");
  EXPECT_EQ(r.status(), 2);
  EXPECT_EQ(status_of(r), QueryStatus::kNotFound);
  EXPECT_EQ(r.error(), "section 'R1/fwd/3': not stored");
  EXPECT_EQ(status_of(make_reply(q)), QueryStatus::kOk);
}
