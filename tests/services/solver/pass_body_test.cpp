// The stored form of an accepted pass (pass_body.h): round trip, and the same bytes for the
// same content whichever agent instance sent it.
#include <gtest/gtest.h>

#include "roadfleet/fleet_solver/pass_body.h"
#include "roadfleet/services/pass_convert.h"

using namespace roadfleet;
using namespace roadfleet::services;

namespace {
Pass small_pass() {
  Pass p;
  p.vehicle_id = "veh-01";
  p.start_utc = "2026-12-01T10:00:00Z";
  p.wheelbase_m = 4.2;
  for (int i = 0; i < 50; ++i) {
    p.t_s.push_back(0.002 * i);
    p.accel_z_mps2.push_back(0.1 * i - 1.0 / 3.0);
    p.pitch_rate_radps.push_back(-0.01 * i);
  }
  p.fixes = {{0, 51.5, -0.1, 15.0}, {25, 51.5001, -0.1001, 15.5}};
  return p;
}
}  // namespace

TEST(PassBody, RoundTripsEveryField) {
  const fleet::Pass sent = to_dds_chunks(small_pass(), "agent-1", 100000)[0];
  const fleet::Pass back = decode_pass_body(encode_pass_body(sent));
  fleet::Pass expected = sent;
  expected.agent_id("");  // not the pass's content
  EXPECT_TRUE(back == expected);
  const Pass a = from_dds(sent), b = from_dds(back);
  EXPECT_EQ(a.t_s, b.t_s);
  EXPECT_EQ(a.accel_z_mps2, b.accel_z_mps2);
  EXPECT_EQ(a.pitch_rate_radps, b.pitch_rate_radps);
  EXPECT_EQ(a.wheelbase_m, b.wheelbase_m);
}

TEST(PassBody, SameContentSameBytesWhicheverAgentSentIt) {
  const Pass p = small_pass();
  EXPECT_EQ(encode_pass_body(to_dds_chunks(p, "agent-1", 100000)[0]),
            encode_pass_body(to_dds_chunks(p, "agent-2", 100000)[0]));
  Pass other = p;
  other.accel_z_mps2[7] += 1e-12;
  EXPECT_NE(encode_pass_body(to_dds_chunks(p, "agent-1", 100000)[0]),
            encode_pass_body(to_dds_chunks(other, "agent-1", 100000)[0]));
}

TEST(PassBody, ATruncatedBodyIsRefused) {
  const std::string body = encode_pass_body(to_dds_chunks(small_pass(), "a", 100000)[0]);
  EXPECT_THROW(decode_pass_body(std::string_view(body).substr(0, body.size() / 2)), std::runtime_error);
}
