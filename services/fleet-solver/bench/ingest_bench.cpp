// Ingest benchmark of a running fleet-solver (tools/bench/service_path.sh): every pass of a
// fleet-pass/1 directory, converted to fleet/passes samples beforehand (to_dds_chunks, as
// a vehicle-agent sends them), written as fast as reliable DDS takes them; then waits for
// every ack. Measures the solver's path (DDS, reassembly, validation, map matching, the
// state DB commit, the ack), not an agent's CSV parsing and spool, so that it compares
// with raw Fast DDS for the same payload (libs/transport transport_bench).
//
//   ingest_bench --dds DDS.yaml --passes DIR [--day-shift N] [--timeout-s 300]
//
// --day-shift N: start times N days later (new pass ids: the same fleet driving again).
// Prints "INGEST passes N accepted A rejected R first_write_unix_s T0 last_write_unix_s T1
// last_ack_unix_s T2 ..." and a human line. Exit 0 when every pass was acked accepted.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <mutex>
#include <set>
#include <string>

#include "roadfleet.h"
#include "roadfleet/passfile/pass_csv.h"
#include "roadfleet/services/pass_convert.h"
#include "roadfleet/transport/config.h"
#include "roadfleet/transport/endpoint.h"
#include "roadfleet/transport/names.h"

using namespace roadfleet;
using namespace roadfleet::services;
namespace fs = std::filesystem;

namespace {
double unix_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}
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
  CLI::App app{"fleet-solver ingest benchmark: pre-converted passes written as fast as DDS takes them"};
  fs::path dds_file, passes_dir;
  int day_shift = 0;
  double timeout_s = 300;
  app.add_option("--dds", dds_file)->required();
  app.add_option("--passes", passes_dir, "fleet-pass/1 directory")->required();
  app.add_option("--day-shift", day_shift, "start times this many days later (new pass ids)");
  app.add_option("--timeout-s", timeout_s);
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::warn);

  std::vector<fleet::Pass> chunks;
  std::set<std::string> ids;
  for (Pass p : read_pass_directory(passes_dir)) {
    if (day_shift) p.start_utc = utc_text(utc_to_unix_ns(p.start_utc) / 1'000'000'000LL + 86400LL * day_shift);
    ids.insert(p.pass_id());
    for (auto& c : to_dds_chunks(p, "ingest-bench", 60000)) chunks.push_back(std::move(c));
  }
  if (ids.empty()) {
    std::fprintf(stderr, "%s: no passes\n", passes_dir.c_str());
    return 2;
  }
  auto dds = transport::DdsConfig::load(dds_file);
  dds.apply_env_overrides();
  transport::Participant participant(dds);
  transport::Publisher<fleet::Pass> pub(participant, transport::topics::kPasses);
  std::mutex m;
  std::condition_variable cv;
  std::set<std::string> accepted, rejected;
  double last_ack = 0;
  transport::Subscriber<fleet::PassAck> acks(participant, transport::topics::kPassAcks, [&](const fleet::PassAck& a) {
    std::lock_guard lk(m);
    if (!ids.count(a.pass_id())) return;
    (a.accepted() ? accepted : rejected).insert(a.pass_id());
    if (!a.accepted()) std::fprintf(stderr, "rejected %s: %s\n", a.pass_id().c_str(), a.reason().c_str());
    last_ack = unix_s();
    cv.notify_all();
  });
  if (!pub.wait_for_matched(1, std::chrono::seconds(30))) {
    std::fprintf(stderr, "no fleet-solver matched within 30 s\n");
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the ack reader's match too
  const double t0 = unix_s();
  for (const auto& c : chunks)
    if (!pub.write(c)) std::fprintf(stderr, "write of %s failed\n", c.pass_id().c_str());
  const double t1 = unix_s();
  std::unique_lock lk(m);
  cv.wait_for(lk, std::chrono::duration<double>(timeout_s),
              [&] { return accepted.size() + rejected.size() >= ids.size(); });
  const std::size_t n = ids.size();
  std::printf("INGEST passes %zu accepted %zu rejected %zu first_write_unix_s %.6f last_write_unix_s %.6f "
              "last_ack_unix_s %.6f\n",
              n, accepted.size(), rejected.size(), t0, t1, last_ack);
  std::printf("ingest: %zu passes (%zu chunks) written in %.2f s, all acked %.2f s after the first write: %.1f passes/s\n",
              n, chunks.size(), t1 - t0, last_ack - t0, last_ack > t0 ? static_cast<double>(n) / (last_ack - t0) : 0.0);
  return accepted.size() == n ? 0 : 1;
}
