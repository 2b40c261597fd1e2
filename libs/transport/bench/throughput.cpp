// Raw Fast DDS throughput of Pass-sized samples between two processes, per participant
// profile. Usage: transport_bench [--seconds 60] [--rate 1000] [--count 200]
//                                 [--profile udp|shm|shm_only|both] [--qos FILE] [--domain D]
//                                 [--secure DIR]
// --secure DIR: DDS Security on (tools/security/make_certs.sh DIR), the writer as role
// vehicle-agent, the reader as fleet-solver: the cost of authentication and encryption.
// Pass payload = seconds * rate samples x 2 channels (double) + GPS fixes at 10 Hz.
// The reader runs in a child process (--role reader); the writer times first write ->
// all samples acknowledged, so the figure includes delivery.
#include <sys/wait.h>
#include <csignal>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/log/Log.hpp>

#include "roadfleet.h"
#include "roadfleet/transport/config.h"
#include "roadfleet/transport/endpoint.h"
#include "roadfleet/transport/names.h"
#include "roadfleet/transport/participant.h"

using namespace roadfleet::transport;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

struct Options {
  double seconds = 60.0;
  double rate_hz = 1000.0;
  int count = 200;
  std::string profile = "both";
  std::string role = "writer";
  std::string qos = std::string(ROADFLEET_SOURCE_DIR) + "/config/dds/qos_profiles.xml";
  int domain = -1;
  std::string secure_dir;  ///< empty: unsecured
};

Participant make_participant(const Options& o, std::string_view profile, int domain, const char* role) {
  if (o.secure_dir.empty()) return Participant(o.qos, profile, domain);
  DdsSecurity sec;
  sec.enabled = true;
  sec.dir = o.secure_dir;
  sec.role = role;
  return Participant(o.qos, profile, domain, &sec, nullptr);
}

fleet::Pass make_pass(const Options& o) {
  const auto n = static_cast<std::size_t>(o.seconds * o.rate_hz);
  fleet::Pass p;
  p.vehicle_id("bench");
  p.agent_id("bench");
  p.model("half_car");
  p.start_utc("2026-12-01T10:00:00Z");
  p.sample_interval_s(1.0 / o.rate_hz);
  std::vector<double> a(n), b(n);
  for (std::size_t k = 0; k < n; ++k) {
    a[k] = 1e-3 * static_cast<double>(k % 1000);
    b[k] = -a[k];
  }
  p.accel_z_mps2(a);
  p.pitch_rate_radps(b);
  const auto step = static_cast<std::size_t>(o.rate_hz / 10.0);
  for (std::size_t k = 0; k < n; k += step) {
    fleet::GpsFix f;
    f.sample_index(static_cast<uint32_t>(k));
    f.lat_deg(53.3);
    f.lon_deg(-6.2);
    f.speed_mps(20);
    p.fixes().push_back(f);
  }
  p.chunk_index(0);
  p.chunk_count(1);
  return p;
}

int run_reader(const Options& o, std::string_view profile, int domain) {
  Participant part = make_participant(o, profile, domain, "fleet-solver");
  std::atomic<int> n{0};
  std::atomic<long long> bytes{0};
  Clock::time_point first{}, last{};
  Subscriber<fleet::Pass> sub(part, topics::kPasses, [&](const fleet::Pass& p) {
    last = Clock::now();
    if (n.load() == 0) first = last;
    bytes += static_cast<long long>(p.accel_z_mps2().size() + p.pitch_rate_radps().size()) * 8;
    ++n;
  });
  // Stop when all arrived, or after 10 s without progress.
  auto progress = Clock::now();
  for (int seen = 0; n.load() < o.count && Clock::now() - progress < 10s;) {
    std::this_thread::sleep_for(5ms);
    if (n.load() != seen) {
      seen = n.load();
      progress = Clock::now();
    }
  }
  const double dt = std::chrono::duration<double>(last - first).count();
  std::printf("  reader: %d/%d samples; first->last %.3f s\n", n.load(), o.count, dt);
  std::fflush(stdout);
  std::this_thread::sleep_for(300ms);  // let the final acks go out
  return n.load() == o.count ? 0 : 1;
}

int run_profile(const Options& o, std::string_view profile, int domain) {
  const fleet::Pass pass = make_pass(o);
  const double payload_mb =
      static_cast<double>(fleet::Pass::getCdrSerializedSize(pass)) / 1e6;
  // The reader is this program re-executed (fork without exec would copy Fast DDS threads' state).
  std::fflush(stdout);
  const std::string prof(profile), dom = std::to_string(domain), cnt = std::to_string(o.count),
                    secs = std::to_string(o.seconds), rate = std::to_string(o.rate_hz);
  const pid_t child = ::fork();
  if (child == 0) {
    std::vector<const char*> args{"transport_bench", "--role",   "reader",   "--profile",    prof.c_str(),
                                  "--domain",        dom.c_str(), "--count", cnt.c_str(),   "--qos",
                                  o.qos.c_str(),     "--seconds", secs.c_str(), "--rate",   rate.c_str()};
    if (!o.secure_dir.empty()) {
      args.push_back("--secure");
      args.push_back(o.secure_dir.c_str());
    }
    args.push_back(nullptr);
    ::execv("/proc/self/exe", const_cast<char* const*>(args.data()));
    std::_Exit(127);
  }

  int rc = 0;
  {
    Participant part = make_participant(o, profile, domain, "vehicle-agent");
    Publisher<fleet::Pass> pub(part, topics::kPasses);
    if (!pub.wait_for_matched(1, 20s)) {
      std::printf("%-28s no reader matched\n", std::string(profile).c_str());
      ::kill(child, SIGTERM);
      rc = 1;
    } else {
      std::this_thread::sleep_for(200ms);
      fleet::Pass p = pass;
      const auto t0 = Clock::now();
      int written = 0;
      for (int i = 0; i < o.count; ++i) {
        p.pass_id("bench/" + std::to_string(i));
        if (pub.write(p)) ++written;
        else std::printf("  write %d failed\n", i);
      }
      const bool acked = pub.wait_for_acknowledgments(120s);
      const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
      std::printf("%-28s %d x %.3f MB: %.1f samples/s, %.1f MB/s (%.2f s%s)\n", std::string(profile).c_str(),
                  written, payload_mb, written / dt, written * payload_mb / dt, dt, acked ? "" : ", NOT all acked");
      rc = acked && written == o.count ? 0 : 1;
    }
    int status = 0;
    ::waitpid(child, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) rc = 1;
  }
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--seconds") o.seconds = std::stod(v);
    else if (k == "--rate") o.rate_hz = std::stod(v);
    else if (k == "--count") o.count = std::stoi(v);
    else if (k == "--profile") o.profile = v;
    else if (k == "--qos") o.qos = v;
    else if (k == "--domain") o.domain = std::stoi(v);
    else if (k == "--role") o.role = v;
    else if (k == "--secure") o.secure_dir = std::filesystem::absolute(v).string();
    else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 2;
    }
  }
  if (std::getenv("ROADFLEET_DDS_LOG_WARNINGS"))
    eprosima::fastdds::dds::Log::SetVerbosity(eprosima::fastdds::dds::Log::Warning);
  set_intraprocess_delivery(false);
  if (o.role == "reader") return run_reader(o, o.profile, o.domain);
  const int domain = o.domain >= 0 ? o.domain : test_domain_id(100);
  std::printf("Pass payload: %.0f s at %.0f Hz, 2 channels; %d samples per profile; domain %d%s\n", o.seconds,
              o.rate_hz, o.count, domain, o.secure_dir.empty() ? "" : "; DDS Security on");
  int rc = 0;
  if (o.profile == "udp" || o.profile == "both") rc |= run_profile(o, profiles::kParticipantUdpLoopback, domain);
  if (o.profile == "shm" || o.profile == "both") rc |= run_profile(o, profiles::kParticipantShmUdp, (domain + 1) % 230);
  if (o.profile == "shm_only" || o.profile == "both")
    rc |= run_profile(o, profiles::kParticipantShmOnly, (domain + 2) % 230);
  return rc;
}
