// fleet/pass_acks instances are unregistered a linger time after their last ack (ack_retirement.h).
#include <gtest/gtest.h>

#include "roadfleet/fleet_solver/ack_retirement.h"

using roadfleet::services::AckRetirement;
using namespace std::chrono_literals;

TEST(AckRetirement, UnregistersALingerAfterTheLastWrite) {
  AckRetirement r(30s);
  const auto t0 = AckRetirement::Clock::time_point{} + 1000s;
  r.written("a", t0);
  r.written("b", t0 + 5s);
  r.written("c", t0 + 10s);
  r.written("a", t0 + 20s);  // acked again (a resend): its instance stays until t0 + 50 s
  EXPECT_EQ(r.pending(), 3u);
  EXPECT_TRUE(r.due(t0 + 29s).empty());
  EXPECT_EQ(r.due(t0 + 35s), (std::vector<std::string>{"b"}));
  EXPECT_EQ(r.due(t0 + 49s), (std::vector<std::string>{"c"}));
  EXPECT_EQ(r.pending(), 1u);
  EXPECT_EQ(r.due(t0 + 50s), (std::vector<std::string>{"a"}));
  EXPECT_EQ(r.pending(), 0u);
  EXPECT_TRUE(r.due(t0 + 1000s).empty());
  r.written("a", t0 + 1000s);  // after retirement: registered again, retired again
  EXPECT_EQ(r.due(t0 + 1030s), (std::vector<std::string>{"a"}));
}
