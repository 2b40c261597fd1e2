// Interop test, Fast DDS side: publishes N SectionProfiles with the known values of
// interop_values.h on fleet/section_profiles (repository QoS, UDP loopback profile),
// prints "READY" and stays alive (transient-local state) until SIGINT/SIGTERM or
// --linger seconds. Usage: interop_fastdds_publisher DOMAIN N [LINGER_S]
#include <cstdio>
#include <cstdlib>
#include <string>

#include "interop_values.h"
#include "roadfleet.h"
#include "roadfleet/transport/config.h"
#include "roadfleet/transport/endpoint.h"
#include "roadfleet/transport/names.h"
#include "roadfleet/transport/shutdown.h"

using namespace roadfleet::transport;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s DOMAIN N [LINGER_S]\n", argv[0]);
    return 2;
  }
  const int domain = std::atoi(argv[1]);
  const int n = std::atoi(argv[2]);
  const int linger_s = argc > 3 ? std::atoi(argv[3]) : 60;
  ShutdownSignal stop;
  Participant part(default_qos_file(), profiles::kParticipantUdpLoopback, domain);
  Publisher<fleet::SectionProfile> pub(part, topics::kSectionProfiles);
  for (int i = 0; i < n; ++i) {
    fleet::SectionProfile s;
    s.section_id("IX/fwd/" + std::to_string(i));
    s.road_id("IX");
    s.direction("fwd");
    s.start_m(100.0 * i);
    s.end_m(100.0 * (i + 1));
    s.spacing_m(0.25);
    std::vector<double> z(interop_elevation_count(i, n));
    for (unsigned k = 0; k < z.size(); ++k) z[k] = interop_elevation(i, k);
    s.elevations_m(std::move(z));
    s.iri_m_per_km(interop_iri(i));
    s.iso8608_class("B");
    s.n_vehicles(2);
    s.n_passes(static_cast<uint32_t>(10 + i));
    s.vehicle_ids({"veh-a", "veh-b"});
    s.revision(3);
    s.updated_unix_ns(1'700'000'000'000'000'000LL + i);
    s.iri_low_m_per_km(0.9 * interop_iri(i));
    s.iri_high_m_per_km(1.2 * interop_iri(i));
    s.flags("few_vehicles");
    if (!pub.write(s)) {
      std::fprintf(stderr, "write %d failed\n", i);
      return 1;
    }
  }
  std::printf("READY %d\n", n);
  std::fflush(stdout);
  stop.wait_for(std::chrono::seconds(linger_s));
  return 0;
}
