#include "roadfleet/services/rendezvous.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "roadfleet/services/peer_set.h"

using namespace roadfleet::services;

namespace {
std::vector<std::string> keys(int n) {
  std::vector<std::string> k;
  for (int i = 0; i < n; ++i) k.push_back("R" + std::to_string(i / 10) + "/fwd/" + std::to_string(i % 10));
  return k;
}
}  // namespace

TEST(Rendezvous, OwnerDoesNotDependOnTheOrderOfTheMembers) {
  const std::vector<std::string> a{"s1", "s2", "s3"}, b{"s3", "s1", "s2"};
  for (const auto& k : keys(200)) EXPECT_EQ(rendezvous_owner(k, a), rendezvous_owner(k, b)) << k;
  EXPECT_EQ(rendezvous_owner("x", {}), "");
  EXPECT_EQ(rendezvous_owner("x", {"only"}), "only");
}

TEST(Rendezvous, KeysSpreadEvenlyAndOnlyTheDeadMembersKeysMove) {
  const std::vector<std::string> three{"fleet-solver-1", "fleet-solver-2", "fleet-solver-3"};
  const std::vector<std::string> two{"fleet-solver-1", "fleet-solver-3"};
  std::map<std::string, int> count;
  int moved = 0, of_dead = 0;
  const auto k = keys(3000);
  for (const auto& key : k) {
    const std::string before = rendezvous_owner(key, three), after = rendezvous_owner(key, two);
    ++count[before];
    if (before == "fleet-solver-2") {
      ++of_dead;
      EXPECT_NE(after, before);
    } else if (after != before) {
      ++moved;
    }
  }
  EXPECT_EQ(moved, 0);  // a survivor's keys stay where they are
  for (const auto& [m, n] : count) EXPECT_NEAR(n, 1000, 100) << m;  // 3000 keys over 3: within 10 %
  EXPECT_EQ(of_dead, count["fleet-solver-2"]);
}

TEST(PeerSet, MembersFollowHealthSamplesAndWriterLiveliness) {
  std::vector<std::vector<std::string>> changes;
  PeerSet set("fleet-solver", "s1", [&](const std::vector<std::string>& m) { changes.push_back(m); });
  EXPECT_EQ(set.members(), (std::vector<std::string>{"s1"}));
  set.on_health("w2", "s2", "fleet-solver");
  set.on_health("w9", "store-1", "profile-store");  // another kind: not a member
  set.on_health("w3", "s3", "fleet-solver");
  set.on_health("w3", "s3", "fleet-solver");  // no change, no callback
  EXPECT_EQ(set.members(), (std::vector<std::string>{"s1", "s2", "s3"}));
  set.on_writer("w2", false);  // liveliness lost
  EXPECT_EQ(set.members(), (std::vector<std::string>{"s1", "s3"}));
  set.on_writer("w2", true);  // back
  EXPECT_EQ(set.members(), (std::vector<std::string>{"s1", "s2", "s3"}));
  set.on_writer("w7", false);  // unknown writer: nothing
  ASSERT_EQ(changes.size(), 4u);
  EXPECT_EQ(changes[2], (std::vector<std::string>{"s1", "s3"}));
}
