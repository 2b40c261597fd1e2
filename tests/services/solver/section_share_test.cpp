#include "roadfleet/fleet_solver/section_share.h"

#include <gtest/gtest.h>

#include <deque>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "roadfleet/fleet_solver/ack_gate.h"

using namespace roadfleet::services;

namespace {
std::vector<std::string> sections() {
  std::vector<std::string> s;
  for (int r = 0; r < 30; ++r)
    for (const char* d : {"fwd", "rev"})
      for (int k = 0; k < 5; ++k) s.push_back("R" + std::to_string(r) + "/" + d + "/" + std::to_string(k));
  return s;
}
fleet::PassAck ack_of(const std::string& pass_id, const std::string& solver) {
  fleet::PassAck a;
  a.pass_id(pass_id);
  a.accepted(true);
  a.solver_id(solver);
  return a;
}
}  // namespace

TEST(SectionShare, RoadOfSection) {
  EXPECT_EQ(road_of_section("R1/fwd/3"), "R1");
  EXPECT_EQ(road_of_section("north/A7/rev/12"), "north/A7");
  EXPECT_EQ(road_of_section("odd"), "odd");
  EXPECT_THROW(parse_share_by("roads"), std::invalid_argument);
}

TEST(SectionShare, EverySectionHasExactlyOneOwnerAmongTheLiveSolvers) {
  const std::vector<std::string> ids{"fleet-solver-1", "fleet-solver-2", "fleet-solver-3"};
  for (const ShareBy by : {ShareBy::kRoad, ShareBy::kSection}) {
    std::deque<SectionShare> solvers;
    for (const auto& id : ids) solvers.emplace_back(id, by);
    for (auto& s : solvers) s.set_members(ids);
    std::map<std::string, int> per_solver;
    std::map<std::string, std::set<std::string>> roads_of;
    for (const auto& sid : sections()) {
      int owners = 0;
      for (std::size_t i = 0; i < solvers.size(); ++i)
        if (solvers[i].owns_section(sid)) ++owners, ++per_solver[ids[i]], roads_of[std::string(road_of_section(sid))].insert(ids[i]);
      EXPECT_EQ(owners, 1) << sid;
    }
    for (const auto& id : ids) EXPECT_GT(per_solver[id], 40) << id;  // 300 sections: none starved
    if (by == ShareBy::kRoad)
      for (const auto& [road, owners] : roads_of) EXPECT_EQ(owners.size(), 1u) << road;  // a road on one solver
    // fleet-solver-2 dies: the two others agree on its sections, and keep their own.
    for (auto* s : {&solvers[0], &solvers[2]}) s->set_members({"fleet-solver-1", "fleet-solver-3"});
    for (const auto& sid : sections()) {
      const bool own1 = solvers[0].owns_section(sid), own3 = solvers[2].owns_section(sid);
      EXPECT_NE(own1, own3) << sid;
    }
  }
  SectionShare alone("fleet-solver-1", ShareBy::kNone);
  alone.set_members(ids);
  EXPECT_TRUE(alone.owns_section("R4/fwd/0"));
  EXPECT_TRUE(alone.owns_pass("veh@1"));
}

TEST(SectionShare, PassSetDigestIgnoresOrderAndSeesEveryPass) {
  EXPECT_EQ(pass_set_digest({"a@1", "b@2", "c@3"}), pass_set_digest({"c@3", "a@1", "b@2"}));
  EXPECT_NE(pass_set_digest({"a@1", "b@2"}), pass_set_digest({"a@1", "b@2", "c@3"}));
  EXPECT_NE(pass_set_digest({"a@1b@2"}), pass_set_digest({"a@1", "b@2"}));
  EXPECT_EQ(pass_set_digest({}).size(), 16u);
}

TEST(AckGate, OneAckPerPassAndTheDeadOwnersAcksTakenOver) {
  const std::vector<std::string> ids{"s1", "s2", "s3"};
  std::deque<SectionShare> shares;
  for (const auto& id : ids) shares.emplace_back(id, ShareBy::kRoad);
  for (auto& s : shares) s.set_members(ids);
  std::map<std::string, int> written;  // pass -> acks written by all solvers
  std::vector<std::unique_ptr<AckGate>> gates;
  for (std::size_t i = 0; i < ids.size(); ++i)
    gates.push_back(std::make_unique<AckGate>(shares[i], [&](const fleet::PassAck& a) { ++written[a.pass_id()]; }));
  for (auto& g : gates) g->release();
  std::vector<std::string> passes;
  for (int i = 0; i < 300; ++i) passes.push_back("veh-" + std::to_string(i % 7) + "@2026-01-01T00:" + std::to_string(i));
  // Every solver stores every pass and offers its ack; s2 dies after the first 200, before
  // its acks of passes 150..199 left it (not seen by the others).
  for (int i = 0; i < 300; ++i) {
    for (std::size_t g = 0; g < gates.size(); ++g) {
      if (g == 1 && i >= 150) continue;  // s2: dead or its writes lost
      gates[g]->offer(ack_of(passes[i], ids[g]));
    }
    // what the others see of the acks written so far (only those written by a live writer)
    for (std::size_t g = 0; g < gates.size(); ++g)
      for (std::size_t o = 0; o < gates.size(); ++o)
        if (o != g && shares[o].owns_pass(passes[i]) && !(o == 1 && i >= 150)) gates[g]->seen(passes[i]);
  }
  // Before the death is known: the dead solver's last passes are acked by nobody, held by two.
  int unacked = 0;
  for (int i = 0; i < 300; ++i) unacked += written[passes[i]] == 0;
  EXPECT_GT(unacked, 20);
  EXPECT_EQ(gates[0]->held() + gates[2]->held(), 2u * static_cast<std::size_t>(unacked));
  // Liveliness lost: s1 and s3 take s2's share.
  for (auto* s : {&shares[0], &shares[2]}) s->set_members({"s1", "s3"});
  gates[0]->members_changed();
  gates[2]->members_changed();
  for (int i = 0; i < 300; ++i) EXPECT_EQ(written[passes[i]], 1) << passes[i];
}

TEST(AckGate, AResendSoonAfterTheAckIsNotAckedAgainALaterOneIs) {
  SectionShare share("s1", ShareBy::kRoad);
  int n = 0;
  AckGate soon(share, [&](const fleet::PassAck&) { ++n; }, std::chrono::seconds(60));
  soon.release();
  soon.offer(ack_of("p1", "s1"));
  soon.offer(ack_of("p1", "s1"));  // the agent resent it when another solver matched
  EXPECT_EQ(n, 1);
  EXPECT_EQ(soon.repeats_suppressed(), 1u);
  AckGate later(share, [&](const fleet::PassAck&) { ++n; }, std::chrono::milliseconds(0));
  later.release();
  later.offer(ack_of("p1", "s1"));
  later.offer(ack_of("p1", "s1"));  // resent after the repeat window: the agent did not get it
  EXPECT_EQ(n, 3);
}

TEST(AckGate, HoldsEverythingUntilReleased) {
  SectionShare share("s1", ShareBy::kRoad);
  int n = 0;
  AckGate gate(share, [&](const fleet::PassAck&) { ++n; });
  gate.offer(ack_of("p1", "s1"));
  gate.offer(ack_of("p2", "s1"));
  gate.seen("p2");  // another solver acked it meanwhile
  EXPECT_EQ(n, 0);
  gate.release();
  EXPECT_EQ(n, 1);
  EXPECT_EQ(gate.held(), 0u);
}
