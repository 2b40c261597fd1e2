// Which passes a section solve uses: the pass window (D20) and the cap, newest first one
// per vehicle in turn (D24; section_passes.h).
#include <gtest/gtest.h>

#include <set>

#include "roadfleet/fleet_solver/section_passes.h"

using namespace roadfleet;
using namespace roadfleet::services;

namespace {
PassSegment seg(const std::string& vehicle, const std::string& start_utc) {
  PassSegment s;
  s.vehicle_id = vehicle;
  s.pass_id = vehicle + "@" + start_utc;
  s.section_id = "R1/fwd/0";
  return s;
}
std::vector<std::string> ids(const std::vector<PassSegment>& v) {
  std::vector<std::string> out;
  for (const auto& s : v) out.push_back(s.pass_id);
  return out;
}
}  // namespace

TEST(SectionPasses, WindowKeepsThePassesBeforeTheNewestAndUnparsedOnes) {
  std::vector<PassSegment> v{seg("a", "2026-01-01T10:00:00Z"), seg("b", "2026-03-01T10:00:00Z"),
                             seg("c", "2026-02-10T10:00:00Z"), seg("d", "not-a-time")};
  EXPECT_EQ(ids(within_window(v, 30)),
            (std::vector<std::string>{"b@2026-03-01T10:00:00Z", "c@2026-02-10T10:00:00Z", "d@not-a-time"}));
  EXPECT_EQ(within_window(v, 0).size(), 4u);  // no window
  EXPECT_EQ(select_section_passes(v, 30, 0).size(), 3u);  // no cap
}

TEST(SectionPasses, CapTakesEveryVehiclesNewestFirstInArrivalOrder) {
  // Vehicle a drove 6 times (hourly), b twice, c once; cap 5: a's, b's and c's newest
  // (round 1), then a's and b's second newest (round 2).
  std::vector<PassSegment> v;
  for (int h = 0; h < 6; ++h) v.push_back(seg("a", "2026-01-01T1" + std::to_string(h) + ":00:00Z"));
  v.push_back(seg("b", "2026-01-01T09:00:00Z"));
  v.push_back(seg("b", "2026-01-01T12:30:00Z"));
  v.push_back(seg("c", "2026-01-01T08:00:00Z"));
  const auto got = select_section_passes(v, 30, 5);
  EXPECT_EQ(ids(got), (std::vector<std::string>{"a@2026-01-01T14:00:00Z", "a@2026-01-01T15:00:00Z",
                                                "b@2026-01-01T09:00:00Z", "b@2026-01-01T12:30:00Z",
                                                "c@2026-01-01T08:00:00Z"}));
  // Cap below the number of vehicles: the newest of as many distinct vehicles as it allows.
  const auto two = select_section_passes(v, 30, 2);
  EXPECT_EQ(ids(two), (std::vector<std::string>{"a@2026-01-01T15:00:00Z", "b@2026-01-01T12:30:00Z"}));
  EXPECT_EQ(select_section_passes(v, 30, 100).size(), v.size());
}
