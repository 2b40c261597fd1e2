// DDS Security test participant (tests/security/run_security.sh). Takes the DDS config
// like every program (--dds FILE, env ROADFLEET_DDS_* incl. ROADFLEET_DDS_SECURITY,
// _SECURITY_DIR and _SECURITY_ROLE), so it runs unsecured, with a foreign fleet's
// certificates or with one of this fleet's roles. Modes:
//   security_probe --dds FILE listen SECONDS
//     reads fleet/section_profiles, fleet/vehicle_calibrations, fleet/health and
//     fleet/query_replies, sends a "sections" query on fleet/queries every 0.5 s, and
//     prints one line of figures:
//       participants_discovered=N authorized=N unauthorized=N matched_writers=N
//       matched_readers=N samples=N replies=N
//     (matched_* are the maxima over the run; participants_discovered counts remote
//     participants Fast DDS reported as discovered).
//   security_probe --dds FILE publish-profile SECONDS
//     tries to write a SectionProfile "INTRUDER/fwd/0" on fleet/section_profiles; prints
//     "refused: <reason>" when the writer cannot be created, else
//     "written matched_readers=N acked=0|1" after SECONDS.
// Exit codes: 0 ran (the figures say what happened), 1 failure, 2 bad command line.
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

#include "roadfleet.h"
#include "roadfleet/services/query_protocol.h"
#include "roadfleet/transport/config.h"
#include "roadfleet/transport/endpoint.h"
#include "roadfleet/transport/names.h"
#include "roadfleet/transport/participant.h"

namespace fdds = eprosima::fastdds::dds;
namespace rt = roadfleet::transport;
using namespace std::chrono_literals;

namespace {

class DiscoveryCounter : public fdds::DomainParticipantListener {
 public:
  std::atomic<int> discovered{0}, authorized{0}, unauthorized{0};
  void on_participant_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status == eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) ++discovered;
  }
#if HAVE_SECURITY
  void onParticipantAuthentication(fdds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    if (info.status == eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT) ++authorized;
    else ++unauthorized;
  }
#endif
};

int usage() {
  std::fprintf(stderr, "usage: security_probe --dds FILE listen|publish-profile SECONDS\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5 || std::strcmp(argv[1], "--dds") != 0) return usage();
  const std::string mode = argv[3];
  const double seconds = std::atof(argv[4]);
  if (!(seconds > 0) || (mode != "listen" && mode != "publish-profile")) return usage();
  const auto run_for = std::chrono::milliseconds(static_cast<long long>(seconds * 1000));
  try {
    auto cfg = rt::DdsConfig::load(argv[2]);
    cfg.apply_env_overrides();
    cfg.security.set_default_role("fleetctl");
    DiscoveryCounter counter;
    rt::Participant p(cfg, &counter);

    if (mode == "publish-profile") {
      std::optional<rt::Publisher<fleet::SectionProfile>> pub;
      try {
        pub.emplace(p, rt::topics::kSectionProfiles);
      } catch (const rt::TransportError& e) {
        std::printf("refused: %s\n", e.what());
        return 0;
      }
      fleet::SectionProfile s;
      s.section_id("INTRUDER/fwd/0");
      s.road_id("INTRUDER");
      s.direction("fwd");
      s.start_m(0.0);
      s.end_m(100.0);
      s.spacing_m(0.25);
      s.elevations_m(std::vector<double>(401, 0.0));
      s.iri_m_per_km(99.0);
      s.iso8608_class("H");
      s.n_vehicles(1);
      s.n_passes(1);
      s.revision(1'000'000);
      std::size_t matched = 0;
      const auto end = std::chrono::steady_clock::now() + run_for;
      while (std::chrono::steady_clock::now() < end) {
        matched = std::max(matched, pub->matched());
        (void)pub->write(s);
        std::this_thread::sleep_for(250ms);
      }
      const bool acked = pub->wait_for_acknowledgments(1s);
      std::printf("written matched_readers=%zu acked=%d\n", matched, acked && matched > 0 ? 1 : 0);
      return 0;
    }

    // listen
    std::atomic<int> replies{0};
    const std::string client_id = "security-probe";
    rt::Subscriber<fleet::SectionProfile> profiles(p, rt::topics::kSectionProfiles, [](const fleet::SectionProfile&) {});
    rt::Subscriber<fleet::VehicleCalibration> calibrations(p, rt::topics::kVehicleCalibrations,
                                                           [](const fleet::VehicleCalibration&) {});
    rt::Subscriber<fleet::Health> health(p, rt::topics::kHealth, [](const fleet::Health&) {});
    rt::Subscriber<fleet::QueryReply> reply_sub(p, rt::topics::kQueryReplies, [&](const fleet::QueryReply& r) {
      if (r.client_id() == client_id) ++replies;
    });
    rt::Publisher<fleet::Query> queries(p, rt::topics::kQueries);
    std::size_t max_writers = 0, max_readers = 0;
    int n = 0;
    const auto end = std::chrono::steady_clock::now() + run_for;
    while (std::chrono::steady_clock::now() < end) {
      max_writers = std::max(max_writers, profiles.matched() + calibrations.matched() + health.matched() +
                                              reply_sub.matched());
      max_readers = std::max(max_readers, queries.matched());
      if (n % 5 == 0)
        (void)queries.write(roadfleet::services::make_query(client_id, client_id + "-" + std::to_string(n),
                                                            roadfleet::services::query_kind::kSections, {}));
      ++n;
      std::this_thread::sleep_for(100ms);
    }
    const std::size_t samples = profiles.received() + calibrations.received() + health.received();
    std::printf(
        "participants_discovered=%d authorized=%d unauthorized=%d matched_writers=%zu matched_readers=%zu "
        "samples=%zu replies=%d\n",
        counter.discovered.load(), counter.authorized.load(), counter.unauthorized.load(), max_writers, max_readers,
        samples, replies.load());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "security_probe: %s\n", e.what());
    return 1;
  }
}
