// In-process DDS tests over the repository QoS profiles, each on its own domain.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <map>
#include <mutex>
#include <thread>

#include "roadfleet.h"
#include "roadfleet/transport/config.h"
#include "roadfleet/transport/endpoint.h"
#include "roadfleet/transport/names.h"
#include "roadfleet/transport/shutdown.h"

using namespace roadfleet::transport;
using namespace std::chrono_literals;

namespace {

const std::filesystem::path kQos = std::filesystem::path(ROADFLEET_SOURCE_DIR) / "config/dds/qos_profiles.xml";

fleet::SectionProfile make_section(int i) {
  fleet::SectionProfile s;
  s.section_id("R1/fwd/" + std::to_string(i));
  s.road_id("R1");
  s.direction("fwd");
  s.start_m(100.0 * i);
  s.end_m(100.0 * (i + 1));
  s.spacing_m(0.25);
  std::vector<double> z(400);
  for (std::size_t k = 0; k < z.size(); ++k) z[k] = 1e-3 * std::sin(0.01 * static_cast<double>(k) * (i + 1));
  s.elevations_m(z);
  s.iri_m_per_km(1.0 + 0.1 * i);
  s.iso8608_class("A");
  s.n_vehicles(3);
  s.n_passes(static_cast<uint32_t>(10 + i));
  s.vehicle_ids({"veh-01", "veh-02", "veh-03"});
  s.revision(1);
  s.updated_unix_ns(1'700'000'000'000'000'000LL + i);
  return s;
}

// Samples must cross the transport, not Fast DDS's in-process shortcut.
struct NoIntraprocess : ::testing::Environment {
  void SetUp() override { set_intraprocess_delivery(false); }
};
const auto* const kEnv = ::testing::AddGlobalTestEnvironment(new NoIntraprocess);

template <class Pred>
bool wait_until(Pred pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

}  // namespace

// 50 keyed instances (> Fast DDS's default limit of 10) reach a subscriber created after
// all were written, in a second participant: transient-local state, reliable, keep-last 1.
TEST(TransportPubSub, LateJoinerGetsEverySectionProfile) {
  const int domain = test_domain_id(1);
  constexpr int kSections = 50;
  Participant writer_side(kQos, profiles::kParticipantUdpLoopback, domain);
  Publisher<fleet::SectionProfile> pub(writer_side, topics::kSectionProfiles);
  for (int i = 0; i < kSections; ++i) ASSERT_TRUE(pub.write(make_section(i))) << "section " << i;
  // Second revision of section 7: keep-last 1 means the late joiner sees only this one.
  auto s7 = make_section(7);
  s7.revision(2);
  s7.iri_m_per_km(9.5);
  ASSERT_TRUE(pub.write(s7));

  std::mutex m;
  std::map<std::string, fleet::SectionProfile> got;
  Participant reader_side(kQos, profiles::kParticipantUdpLoopback, domain);
  Subscriber<fleet::SectionProfile> sub(reader_side, topics::kSectionProfiles, [&](const fleet::SectionProfile& s) {
    std::lock_guard lock(m);
    got[s.section_id()] = s;
  });
  ASSERT_TRUE(sub.wait_for_matched(1, 10s));
  ASSERT_TRUE(wait_until(
      [&] {
        std::lock_guard lock(m);
        return got.size() == kSections;
      },
      10s));
  std::lock_guard lock(m);
  EXPECT_EQ(sub.received(), static_cast<std::size_t>(kSections));  // only the latest revision of 7
  for (int i = 0; i < kSections; ++i) {
    const auto& s = got.at("R1/fwd/" + std::to_string(i));
    const auto want = i == 7 ? s7 : make_section(i);
    EXPECT_EQ(s.revision(), want.revision());
    EXPECT_DOUBLE_EQ(s.iri_m_per_km(), want.iri_m_per_km());
    EXPECT_EQ(s.elevations_m(), want.elevations_m());
    EXPECT_EQ(s.vehicle_ids(), want.vehicle_ids());
    EXPECT_EQ(s.n_passes(), want.n_passes());
  }
}

class TransportPass : public ::testing::TestWithParam<std::string_view> {};

// A 10 s pass at 1 kHz (10 000 samples x 2 channels, ~160 kB, fragmented) flows reliably
// and bit-exactly, three times in a row, over each participant profile.
TEST_P(TransportPass, TenSecondPassFlowsReliably) {
  const int domain = test_domain_id(GetParam() == profiles::kParticipantShmUdp    ? 3
                                    : GetParam() == profiles::kParticipantShmOnly ? 7
                                                                                  : 2);
  Participant a(kQos, GetParam(), domain);
  Participant b(kQos, GetParam(), domain);
  std::mutex m;
  std::vector<fleet::Pass> got;
  Subscriber<fleet::Pass> sub(b, topics::kPasses, [&](const fleet::Pass& p) {
    std::lock_guard lock(m);
    got.push_back(p);
  });
  Publisher<fleet::Pass> pub(a, topics::kPasses);
  ASSERT_TRUE(pub.wait_for_matched(1, 10s));

  fleet::Pass pass;
  pass.vehicle_id("veh-01");
  pass.agent_id("agent-1");
  pass.model("half_car");
  pass.start_utc("2026-12-01T10:00:00Z");
  pass.start_unix_ns(1'796'119'200'000'000'000LL);
  pass.sample_interval_s(1e-3);
  std::vector<double> az(10000), pr(10000);
  for (std::size_t k = 0; k < az.size(); ++k) {
    az[k] = 0.1 * std::sin(0.0123 * static_cast<double>(k));
    pr[k] = 0.01 * std::cos(0.0071 * static_cast<double>(k));
  }
  pass.accel_z_mps2(az);
  pass.pitch_rate_radps(pr);
  for (uint32_t k = 0; k < 10000; k += 100) {
    fleet::GpsFix f;
    f.sample_index(k);
    f.lat_deg(53.3 + 1e-6 * k);
    f.lon_deg(-6.22);
    f.speed_mps(20.0);
    pass.fixes().push_back(f);
  }
  pass.chunk_index(0);
  pass.chunk_count(1);
  for (int i = 0; i < 3; ++i) {
    pass.pass_id("veh-01/" + std::to_string(i));
    ASSERT_TRUE(pub.write(pass));
  }
  ASSERT_TRUE(wait_until(
      [&] {
        std::lock_guard lock(m);
        return got.size() == 3;
      },
      15s));
  std::lock_guard lock(m);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(got[i].pass_id(), "veh-01/" + std::to_string(i));  // reliable + in order
    EXPECT_EQ(got[i].accel_z_mps2(), az);
    EXPECT_EQ(got[i].pitch_rate_radps(), pr);
    ASSERT_EQ(got[i].fixes().size(), 100u);
    EXPECT_EQ(got[i].fixes()[99].sample_index(), 9900u);
  }
}

INSTANTIATE_TEST_SUITE_P(Profiles, TransportPass,
                         ::testing::Values(profiles::kParticipantUdpLoopback, profiles::kParticipantShmUdp,
                                           profiles::kParticipantShmOnly),
                         [](const auto& info) {
                           if (info.param == profiles::kParticipantUdpLoopback) return std::string("UdpLoopback");
                           if (info.param == profiles::kParticipantShmUdp) return std::string("ShmUdp");
                           return std::string("ShmOnly");
                         });

// Request/reply over two topics, matched by the correlation id in the payload.
TEST(TransportPubSub, QueryReplyByCorrelationId) {
  const int domain = test_domain_id(4);
  Participant server(kQos, profiles::kParticipantUdpLoopback, domain);
  Participant client(kQos, profiles::kParticipantUdpLoopback, domain);
  Publisher<fleet::QueryReply> replies(server, topics::kQueryReplies);
  Subscriber<fleet::Query> queries(server, topics::kQueries, [&](const fleet::Query& q) {
    fleet::QueryReply r;
    r.correlation_id(q.correlation_id());
    r.client_id(q.client_id());
    r.status(q.kind() == "section" ? 0 : 1);
    if (q.kind() == "section") r.profiles().push_back(make_section(std::stoi(q.arguments().at(0).value())));
    replies.write(r);
  });
  std::mutex m;
  std::map<std::string, fleet::QueryReply> got;
  Subscriber<fleet::QueryReply> reply_sub(client, topics::kQueryReplies, [&](const fleet::QueryReply& r) {
    std::lock_guard lock(m);
    got[r.correlation_id()] = r;
  });
  Publisher<fleet::Query> ask(client, topics::kQueries);
  ASSERT_TRUE(ask.wait_for_matched(1, 10s));
  ASSERT_TRUE(replies.wait_for_matched(1, 10s));
  fleet::Query q;
  q.client_id("c1");
  q.correlation_id("c1-1");
  q.kind("section");
  fleet::Argument arg;
  arg.name("section_id");
  arg.value("5");
  q.arguments({arg});
  ASSERT_TRUE(ask.write(q));
  q.correlation_id("c1-2");
  q.kind("bogus");
  ASSERT_TRUE(ask.write(q));
  ASSERT_TRUE(wait_until(
      [&] {
        std::lock_guard lock(m);
        return got.size() == 2;
      },
      10s));
  std::lock_guard lock(m);
  EXPECT_EQ(got["c1-1"].status(), 0);
  ASSERT_EQ(got["c1-1"].profiles().size(), 1u);
  EXPECT_EQ(got["c1-1"].profiles()[0].section_id(), "R1/fwd/5");
  EXPECT_EQ(got["c1-2"].status(), 1);
}

// Registered instances, dispose, and a subscriber destroyed after its participant object.
TEST(TransportPubSub, InstancesDisposeAndDestructionOrder) {
  const int domain = test_domain_id(5);
  auto p = std::make_unique<Participant>(kQos, profiles::kParticipantUdpLoopback, domain);
  Publisher<fleet::Health> pub(*p, topics::kHealth);
  std::atomic<int> n{0};
  auto sub = std::make_unique<Subscriber<fleet::Health>>(*p, topics::kHealth, [&](const fleet::Health&) { ++n; });
  ASSERT_TRUE(pub.wait_for_matched(1, 10s));
  fleet::Health h;
  h.service_id("solver-1");
  h.service_kind("fleet-solver");
  h.state("running");
  const auto handle = pub.register_instance(h);
  ASSERT_TRUE(handle.valid);
  ASSERT_TRUE(pub.write(h, handle));
  ASSERT_TRUE(wait_until([&] { return n.load() == 1; }, 5s));
  ASSERT_TRUE(pub.dispose(h));
  EXPECT_TRUE(wait_until([&] { return sub->disposed() >= 1; }, 5s));
  p.reset();    // endpoints keep the participant alive
  sub.reset();  // then the reader goes, then (with pub) the participant
}

TEST(TransportPubSub, UnknownProfilesAreNamed) {
  try {
    Participant p(kQos, "no_such_participant_profile", test_domain_id(6));
    ADD_FAILURE() << "expected TransportError";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_participant_profile"), std::string::npos);
  }
  Participant p(kQos, profiles::kParticipantUdpLoopback, test_domain_id(6));
  try {
    Publisher<fleet::Health> pub(p, "fleet/health", "no_such_writer_profile");
    ADD_FAILURE() << "expected TransportError";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_writer_profile"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("fleet/health"), std::string::npos);
  }
}

TEST(TransportShutdown, RequestWakesWaiters) {
  ShutdownSignal sig;
  EXPECT_FALSE(sig.wait_for(20ms));
  std::thread t([&] { sig.request(); });
  EXPECT_TRUE(sig.wait_for(5s));
  t.join();
  EXPECT_TRUE(sig.requested());
}

TEST(TransportShutdown, CatchesSigterm) {
  ShutdownSignal sig;
  std::raise(SIGTERM);
  EXPECT_TRUE(sig.wait_for(5s));
  EXPECT_EQ(sig.signal_number(), SIGTERM);
}
