// One agent process of the load test: the vehicle-agent's delivery logic (AgentCore and
// its SQLite spool, services/vehicle-agent) for a share of a simulated fleet, releasing
// passes into the spool at a fixed rate (compressed time: a vehicle drives again long
// before the real next drive), so that several of these processes together offer a known
// passes/s to the fleet-solver.
//
//   load_agents --dds DDS.yaml --passes DIR --shard K --shards N --rate R --duration-s T
//               --spool FILE [--drain-s 120] [--resend-interval-s 60]
//
// Vehicles of DIR (sorted by id) with index % N == K are this process's. Pass i is released
// at i / R seconds: the fleet's passes in turn, each round shifted by one hour (new pass
// ids). After T seconds no more are released; the process waits up to --drain-s for the
// remaining verdicts. Prints a line per 10 s (released, acked, pending) and a final
// "RESULT" line: released, acked, rejected, acks seen per pass (exactly once?), resends.
// Exit 0 when every released pass was acked accepted exactly once, 1 otherwise.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "roadfleet.h"
#include "roadfleet/passfile/pass_csv.h"
#include "roadfleet/services/pass_convert.h"
#include "roadfleet/transport/config.h"
#include "roadfleet/transport/endpoint.h"
#include "roadfleet/transport/names.h"
#include "roadfleet/transport/shutdown.h"
#include "roadfleet/vehicle_agent/agent_core.h"

using namespace roadfleet;
using namespace roadfleet::services;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {
std::string utc_text(std::int64_t unix_s) {
  const std::time_t t = static_cast<std::time_t>(unix_s);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"load-test agent process: a share of a simulated fleet at a fixed pass rate"};
  fs::path dds_file, passes_dir, spool_file;
  int shard = 0, shards = 1;
  double rate = 1.0, duration_s = 60, drain_s = 120, resend_s = 60;
  app.add_option("--dds", dds_file)->required();
  app.add_option("--passes", passes_dir, "fleet-pass/1 directory of the fleet")->required();
  app.add_option("--shard", shard);
  app.add_option("--shards", shards);
  app.add_option("--rate", rate, "passes/s released by this process");
  app.add_option("--duration-s", duration_s);
  app.add_option("--drain-s", drain_s);
  app.add_option("--resend-interval-s", resend_s);
  app.add_option("--spool", spool_file)->required();
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::warn);

  std::vector<Pass> all = read_pass_directory(passes_dir);
  std::set<std::string> vehicles;
  for (const auto& p : all) vehicles.insert(p.vehicle_id);
  const std::vector<std::string> ids(vehicles.begin(), vehicles.end());
  std::set<std::string> mine;
  for (std::size_t i = 0; i < ids.size(); ++i)
    if (static_cast<int>(i % static_cast<std::size_t>(shards)) == shard) mine.insert(ids[i]);
  std::vector<Pass> base;
  for (auto& p : all)
    if (mine.count(p.vehicle_id)) base.push_back(std::move(p));
  if (base.empty()) {
    std::fprintf(stderr, "shard %d/%d: no passes\n", shard, shards);
    return 2;
  }

  auto dds = transport::DdsConfig::load(dds_file);
  dds.apply_env_overrides();
  transport::ShutdownSignal shutdown;
  transport::Participant participant(dds);
  transport::Publisher<fleet::Pass> pub(participant, transport::topics::kPasses);
  fs::remove(spool_file);
  PassSpool spool(spool_file);
  AgentSettings settings;
  settings.agent_id = "load-agent-" + std::to_string(shard);
  settings.resend_interval_s = resend_s;
  AgentCore core(spool, {}, settings, [&](const fleet::Pass& c) { return pub.write(c); });

  std::mutex m;
  std::set<std::string> released_ids;
  std::map<std::string, int> acks_seen;  // our passes: acks observed on the topic
  std::size_t rejected_acks = 0;
  transport::Subscriber<fleet::PassAck> acks(participant, transport::topics::kPassAcks, [&](const fleet::PassAck& a) {
    {
      std::lock_guard lk(m);
      if (!released_ids.count(a.pass_id())) return;
      ++acks_seen[a.pass_id()];
      if (!a.accepted()) {
        ++rejected_acks;
        std::fprintf(stderr, "rejected %s: %s\n", a.pass_id().c_str(), a.reason().c_str());
      }
    }
    core.on_ack(a);
  });
  if (!pub.wait_for_matched(1, std::chrono::seconds(30))) {
    std::fprintf(stderr, "shard %d: no fleet-solver matched within 30 s\n", shard);
    return 1;
  }

  const std::int64_t base_s = utc_to_unix_ns(base.front().start_utc) / 1'000'000'000LL;
  const auto t0 = Clock::now();
  const auto release_end = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(duration_s));
  const auto drain_end = release_end + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(drain_s));
  std::size_t released = 0;
  auto next_report = t0 + std::chrono::seconds(10);
  AgentStatus st;
  while (!shutdown.requested()) {
    const auto now = Clock::now();
    const double elapsed = std::chrono::duration<double>(now - t0).count();
    while (now < release_end && static_cast<double>(released) < elapsed * rate) {
      Pass p = base[released % base.size()];
      const std::int64_t round = static_cast<std::int64_t>(released / base.size());
      p.start_utc = utc_text(base_s + round * 3600 + static_cast<std::int64_t>(released % base.size()));
      {
        std::lock_guard lk(m);
        released_ids.insert(p.pass_id());
      }
      spool.add(p);
      ++released;
    }
    st = core.step(now, pub.matched(), [&] { return shutdown.requested(); });
    if (now >= next_report) {
      std::printf("t=%5.0f s shard %d: released %zu, acked %.0f, pending %zu\n", elapsed, shard, released, st.acked,
                  st.pending);
      std::fflush(stdout);
      next_report += std::chrono::seconds(10);
    }
    if (now >= release_end && st.pending == 0) break;
    if (now >= drain_end) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::seconds(2));  // late duplicate acks would show here
  std::size_t once = 0, more = 0, never = 0;
  {
    std::lock_guard lk(m);
    for (const auto& id : released_ids) {
      const int n = acks_seen.count(id) ? acks_seen[id] : 0;
      once += n == 1;
      more += n > 1;
      never += n == 0;
    }
  }
  const double resends = st.published - static_cast<double>(released);
  std::printf("RESULT shard %d: vehicles %zu, released %zu in %.0f s (%.2f passes/s), acked %.0f, rejected %zu, "
              "acks seen once %zu, more than once %zu, never %zu, resends %.0f, pending %zu\n",
              shard, mine.size(), released, duration_s, static_cast<double>(released) / duration_s, st.acked,
              rejected_acks, once, more, never, resends, st.pending);
  pub.wait_for_acknowledgments(std::chrono::seconds(2));
  return (once == released && rejected_acks == 0 && st.pending == 0) ? 0 : 1;
}
