// Hostile DDS participant: publishes malformed samples on every topic the running services
// read (fleet/passes and fleet/queries of the fleet-solver, fleet/section_profiles,
// fleet/vehicle_calibrations and fleet/queries of the profile-store) and checks that each
// is rejected with a reason (PassAck.reason, QueryReply.error, a health counter), that
// both services stay up and keep working (a valid pass is accepted at the end), and that
// their resident memory (VmRSS of the pids on fleet/health) stays within a bound.
//
//   hostile_input --dds DDS.yaml --pass VALID.csv --roads ROADS.geojson
//                 --solver-id ID --store-id ID [--rss-bound-mb 64] [--huge-mb 100]
//                 [--chunk-timeout-s 3] [--max-partial-passes 8] [--max-partial-per-vehicle 2]
//
// The limits given must be those of the services' configuration (run_hostile.sh writes
// both). Prints one line per case and the RSS figures; exit 0 when every case behaved,
// 1 otherwise (each failure printed as "FAIL ...").
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "roadfleet.h"
#include "roadfleet/geo/road_network.h"
#include "roadfleet/passfile/pass_csv.h"
#include "roadfleet/services/pass_convert.h"
#include "roadfleet/transport/config.h"
#include "roadfleet/transport/endpoint.h"
#include "roadfleet/transport/names.h"

using namespace roadfleet;
using namespace std::chrono_literals;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

int failures = 0;
void fail(const std::string& what) {
  std::printf("FAIL %s\n", what.c_str());
  std::fflush(stdout);
  ++failures;
}

template <class Pred>
bool wait_until(Pred pred, std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  while (!pred()) {
    if (Clock::now() > end) return false;
    std::this_thread::sleep_for(20ms);
  }
  return true;
}

/// VmRSS of a process in MiB (-1 if it is gone).
double rss_mib(unsigned pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return -1;
}

bool alive(unsigned pid) { return pid > 0 && ::kill(static_cast<pid_t>(pid), 0) == 0; }

struct Monitor {
  std::mutex m;
  std::condition_variable cv;
  std::map<std::string, std::vector<fleet::PassAck>> acks;  // by pass_id
  std::map<std::string, fleet::QueryReply> replies;         // by correlation_id
  std::map<std::string, fleet::Health> health;              // by service_id

  double counter(const std::string& service, const std::string& name) {
    std::lock_guard lk(m);
    auto it = health.find(service);
    if (it == health.end()) return -1;
    for (const auto& c : it->second.counters())
      if (c.name() == name) return c.value();
    return -1;
  }
  std::optional<fleet::Health> health_of(const std::string& service) {
    std::lock_guard lk(m);
    auto it = health.find(service);
    if (it == health.end()) return std::nullopt;
    return it->second;
  }
  std::optional<fleet::PassAck> wait_ack(const std::string& pass_id, std::size_t nth, std::chrono::milliseconds t) {
    std::unique_lock lk(m);
    if (!cv.wait_for(lk, t, [&] { return acks[pass_id].size() > nth; })) return std::nullopt;
    return acks[pass_id][nth];
  }
  std::size_t ack_count(const std::string& pass_id) {
    std::lock_guard lk(m);
    auto it = acks.find(pass_id);
    return it == acks.end() ? 0 : it->second.size();
  }
  std::optional<fleet::QueryReply> wait_reply(const std::string& id, std::chrono::milliseconds t) {
    std::unique_lock lk(m);
    if (!cv.wait_for(lk, t, [&] { return replies.count(id) > 0; })) return std::nullopt;
    return replies[id];
  }
};

/// Writes through a Fast DDS writer; false (printed) when the writer itself refuses the
/// sample: Fast DDS 2.9 serializes a key into a fixed buffer (256 bytes for a string key)
/// and throws on a longer one, so such a sample never leaves a Fast DDS participant.
template <class Publisher, class Sample>
bool guarded_write(Publisher& pub, const Sample& sample, const std::string& name) {
  try {
    return pub.write(sample);
  } catch (const std::exception& e) {
    std::printf("case %-28s not sendable: the Fast DDS writer throws %s\n", name.c_str(), e.what());
    return false;
  }
}

fleet::Argument arg(const std::string& n, const std::string& v) {
  fleet::Argument a;
  a.name(n);
  a.value(v);
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hostile DDS input against the running roadfleet services"};
  fs::path dds_file, pass_file, roads_file;
  std::string solver_id, store_id;
  double rss_bound_mb = 64, huge_mb = 100;
  int chunk_timeout_s = 3;
  std::size_t max_partial = 8, max_partial_per_vehicle = 2;
  app.add_option("--dds", dds_file, "DDS config YAML")->required();
  app.add_option("--pass", pass_file, "a valid fleet-pass/1 file on the roads")->required();
  app.add_option("--roads", roads_file, "road network GeoJSON of the services")->required();
  app.add_option("--solver-id", solver_id)->required();
  app.add_option("--store-id", store_id)->required();
  app.add_option("--rss-bound-mb", rss_bound_mb, "allowed VmRSS growth per service over the attacks");
  app.add_option("--huge-mb", huge_mb, "size of the oversized samples");
  app.add_option("--chunk-timeout-s", chunk_timeout_s, "the solver's chunk_timeout_s");
  app.add_option("--max-partial-passes", max_partial, "the solver's max_partial_passes");
  app.add_option("--max-partial-per-vehicle", max_partial_per_vehicle, "the solver's max_partial_passes_per_vehicle");
  CLI11_PARSE(app, argc, argv);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);

  auto dds = transport::DdsConfig::load(dds_file);
  dds.apply_env_overrides();
  const Pass valid = read_pass_csv(pass_file);
  const RoadNetwork net = load_road_network(roads_file);
  transport::Participant participant(dds);
  Monitor mon;
  transport::Subscriber<fleet::PassAck> ack_sub(participant, transport::topics::kPassAcks, [&](const fleet::PassAck& a) {
    std::lock_guard lk(mon.m);
    mon.acks[a.pass_id()].push_back(a);
    mon.cv.notify_all();
  });
  transport::Subscriber<fleet::QueryReply> reply_sub(participant, transport::topics::kQueryReplies,
                                                     [&](const fleet::QueryReply& r) {
                                                       if (r.client_id() != "hostile") return;
                                                       std::lock_guard lk(mon.m);
                                                       mon.replies[r.correlation_id()] = r;
                                                       mon.cv.notify_all();
                                                     });
  transport::Subscriber<fleet::Health> health_sub(participant, transport::topics::kHealth, [&](const fleet::Health& h) {
    std::lock_guard lk(mon.m);
    mon.health[h.service_id()] = h;
    mon.cv.notify_all();
  });
  transport::Publisher<fleet::Pass> passes(participant, transport::topics::kPasses);
  transport::Publisher<fleet::Query> queries(participant, transport::topics::kQueries);
  transport::Publisher<fleet::Query> admin_queries(participant, transport::topics::kAdminQueries);  // resolve
  transport::Publisher<fleet::SectionProfile> profiles(participant, transport::topics::kSectionProfiles);
  transport::Publisher<fleet::VehicleCalibration> calibrations(participant, transport::topics::kVehicleCalibrations);

  const auto running = [&](const std::string& id) {
    auto h = mon.health_of(id);
    return h && h->state() == "running";
  };
  if (!wait_until([&] { return running(solver_id) && running(store_id); }, 30s)) {
    fail("services not running on fleet/health within 30 s");
    return 1;
  }
  // Readers: the solver (passes, admin queries), the store (profiles x2 with its own writer,
  // calibrations, queries).
  if (!passes.wait_for_matched(1, 10s) || !queries.wait_for_matched(1, 10s) || !admin_queries.wait_for_matched(1, 10s) || !profiles.wait_for_matched(1, 10s) ||
      !calibrations.wait_for_matched(1, 10s) || !ack_sub.wait_for_matched(1, 10s) ||
      !reply_sub.wait_for_matched(2, 10s)) {
    fail("endpoints did not match within 10 s");
    return 1;
  }
  const unsigned solver_pid = mon.health_of(solver_id)->pid(), store_pid = mon.health_of(store_id)->pid();

  const auto template_chunk = [&] {
    auto chunks = services::to_dds_chunks(valid, "hostile-agent", 1'000'000);
    return chunks.at(0);
  };
  const auto send_pass = [&](const fleet::Pass& p) {
    if (!passes.write(p)) fail("write of pass " + p.pass_id().substr(0, 80) + " failed");
  };
  const auto expect_ack = [&](const std::string& name, const std::string& pass_id, bool accepted,
                              const std::string& reason_part, std::size_t nth = 0) {
    const auto t0 = Clock::now();
    const auto a = mon.wait_ack(pass_id, nth, 60s);
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!a) return fail(name + ": no ack within 60 s");
    if (a->accepted() != accepted) return fail(name + ": accepted=" + std::to_string(a->accepted()) + " " + a->reason());
    if (a->reason().find(reason_part) == std::string::npos)
      return fail(name + ": reason '" + a->reason() + "' lacks '" + reason_part + "'");
    std::printf("case %-28s %s in %.2f s: %s\n", name.c_str(), accepted ? "accepted" : "rejected", s,
                a->reason().substr(0, 140).c_str());
    std::fflush(stdout);
  };

  // 0. A valid pass first: accepted (also brings the services to their working size).
  const fleet::Pass good = template_chunk();
  send_pass(good);
  expect_ack("valid pass", good.pass_id(), true, "");
  std::this_thread::sleep_for(3s);  // its solve attempt and health period
  const double solver_rss0 = rss_mib(solver_pid), store_rss0 = rss_mib(store_pid);
  std::printf("RSS before the attacks: fleet-solver %.1f MiB, profile-store %.1f MiB\n", solver_rss0, store_rss0);

  // 1. fleet/passes: malformed content, one case per pass id.
  struct PassCase {
    std::string name, reason;
    std::function<void(fleet::Pass&)> mutate;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<PassCase> cases{
      {"accel NaN", "accel_z_mps2[10]: not finite", [&](fleet::Pass& p) { p.accel_z_mps2()[10] = nan; }},
      {"pitch rate +Inf", "pitch_rate_radps[7]: not finite", [&](fleet::Pass& p) { p.pitch_rate_radps()[7] = inf; }},
      {"negative interval", "sample_interval_s", [&](fleet::Pass& p) { p.sample_interval_s(-0.002); }},
      {"NaN interval", "sample_interval_s", [&](fleet::Pass& p) { p.sample_interval_s(nan); }},
      {"absurd rate 1 GHz", "sample rate", [&](fleet::Pass& p) { p.sample_interval_s(1e-9); }},
      {"rate 1 Hz", "sample rate", [&](fleet::Pass& p) { p.sample_interval_s(1.0); }},
      {"fix lat NaN", "lat/lon", [&](fleet::Pass& p) { p.fixes()[1].lat_deg(nan); }},
      {"fix lon 500 deg", "lat/lon", [&](fleet::Pass& p) { p.fixes()[2].lon_deg(500); }},
      {"fix speed negative", "speed_mps", [&](fleet::Pass& p) { p.fixes()[1].speed_mps(-20); }},
      {"fix speed Inf", "speed_mps", [&](fleet::Pass& p) { p.fixes()[1].speed_mps(inf); }},
      {"fix index out of range", "sample_index", [&](fleet::Pass& p) { p.fixes()[3].sample_index(4'000'000'000u); }},
      {"fixes out of order", "increasing", [&](fleet::Pass& p) { p.fixes()[2].sample_index(p.fixes()[1].sample_index()); }},
      {"chunk_index >= count", "chunk_index", [&](fleet::Pass& p) { p.chunk_index(5); p.chunk_count(2); }},
      {"chunk_count 0", "chunk_count is 0", [&](fleet::Pass& p) { p.chunk_count(0); }},
      {"chunk_count 4e9", "chunk_count", [&](fleet::Pass& p) { p.chunk_count(4'000'000'000u); p.chunk_index(1); }},
      {"model unknown", "model", [&](fleet::Pass& p) { p.model("tricycle"); }},
      {"model changed", "known as half_car", [&](fleet::Pass& p) { p.model("sprung_mass"); p.pitch_rate_radps({}); p.wheelbase_m(0); }},
      {"pitch rates missing", "pitch", [&](fleet::Pass& p) { p.pitch_rate_radps({}); }},
      {"wheelbase 1e9 m", "wheelbase_m", [&](fleet::Pass& p) { p.wheelbase_m(1e9); }},
      {"wheelbase -Inf", "wheelbase_m", [&](fleet::Pass& p) { p.wheelbase_m(-inf); }},
      {"start_utc malformed", "start_utc", [&](fleet::Pass& p) { p.start_utc("yesterday"); }},
      {"vehicle_id empty", "vehicle_id", [&](fleet::Pass& p) { p.vehicle_id(""); }},
      {"vehicle_id with comma", "vehicle_id", [&](fleet::Pass& p) { p.vehicle_id("veh,01"); }},
      {"vehicle_id 10 kB", "vehicle_id: 10000 bytes", [&](fleet::Pass& p) { p.vehicle_id(std::string(10000, 'v')); }},
      {"3 samples", "samples", [&](fleet::Pass& p) {
         p.accel_z_mps2({0.0, 0.1, 0.2});
         p.pitch_rate_radps({0.0, 0.0, 0.0});
         p.fixes({});
       }},
      {"no GPS fixes", "fixes", [&](fleet::Pass& p) { p.fixes({}); }},
      {"off the road network", "map matching", [&](fleet::Pass& p) {
         for (auto& f : p.fixes()) f.lat_deg(f.lat_deg() - 10.0);
       }},
  };
  int n = 0;
  for (const auto& c : cases) {
    fleet::Pass p = template_chunk();
    p.pass_id("hostile/" + std::to_string(++n) + "@" + p.start_utc());
    c.mutate(p);
    send_pass(p);
    expect_ack(c.name, p.pass_id(), false, c.reason);
  }

  // A pass id too long to be an ack's key (Fast DDS serializes keys into 256 bytes): the
  // solver rejects it with a log line and a counter; it cannot be acked.
  {
    const double before = mon.counter(solver_id, "chunks_oversized");
    fleet::Pass p = template_chunk();
    p.pass_id(std::string(300, 'p'));
    send_pass(p);
    if (!wait_until([&] { return mon.counter(solver_id, "chunks_oversized") >= before + 1; }, 20s))
      fail("pass_id 300 bytes: chunks_oversized did not grow");
    else
      std::printf("case %-28s rejected (chunks_oversized %.0f), no ack possible for such a key\n", "pass_id 300 bytes",
                  mon.counter(solver_id, "chunks_oversized"));
  }

  // 2. Oversized samples (huge_mb): rejected before they are queued. Half-car: one array.
  const std::size_t huge_values = static_cast<std::size_t>(huge_mb * 1024 * 1024 / 8);
  {
    fleet::Pass p = template_chunk();
    p.pass_id("hostile/huge@" + p.start_utc());
    p.accel_z_mps2(std::vector<double>(huge_values, 0.01));
    p.pitch_rate_radps({});
    const auto t0 = Clock::now();
    send_pass(p);
    expect_ack(std::to_string(static_cast<int>(huge_mb)) + " MB pass sample", p.pass_id(), false, "max_chunk_samples");
    std::printf("  (%.1f s from write to ack; fleet-solver VmRSS %.1f MiB)\n",
                std::chrono::duration<double>(Clock::now() - t0).count(), rss_mib(solver_pid));
  }

  // 3. A pass id reused with other content: rejected, the stored pass untouched; the
  // original content again is a duplicate, acked accepted.
  {
    fleet::Pass p = good;
    p.accel_z_mps2()[100] += 0.5;
    send_pass(p);
    expect_ack("pass id reused, other data", good.pass_id(), false, "reused", 1);
    send_pass(good);
    expect_ack("pass id reused, same data", good.pass_id(), true, "", 2);
  }

  // 4. Partial passes: a chunk that never completes expires; a flood of first chunks is
  // capped (max_partial_passes, per vehicle); refused chunks are not acked.
  const double refused0 = mon.counter(solver_id, "chunks_refused");
  const double expired0 = mon.counter(solver_id, "partial_passes_expired");
  std::vector<std::string> partial_ids;
  for (std::size_t i = 0; i < max_partial_per_vehicle + 3; ++i) {  // one vehicle: its own cap
    fleet::Pass p = template_chunk();
    p.pass_id("hostile/same-vehicle-" + std::to_string(i) + "@" + p.start_utc());
    p.vehicle_id("hostile-v");
    p.chunk_count(2);
    send_pass(p);
    partial_ids.push_back(p.pass_id());
  }
  const std::size_t n_flood = max_partial + 6;
  for (std::size_t i = 0; i < n_flood; ++i) {  // many vehicles: the total cap
    fleet::Pass p = template_chunk();
    p.pass_id("hostile/partial-" + std::to_string(i) + "@" + p.start_utc());
    p.vehicle_id("hostile-" + std::to_string(i));
    p.chunk_index(0);
    p.chunk_count(3);
    send_pass(p);
    partial_ids.push_back(p.pass_id());
  }
  const double want_refused = static_cast<double>(n_flood - max_partial + max_partial_per_vehicle + 3);
  if (!wait_until([&] { return mon.counter(solver_id, "chunks_refused") >= refused0 + want_refused; }, 20s))
    fail("partial flood: chunks_refused " + std::to_string(mon.counter(solver_id, "chunks_refused") - refused0) +
         ", expected " + std::to_string(want_refused));
  else
    std::printf("case %-28s %.0f first chunks refused (not acked), %.0f partial passes held (max %zu)\n",
                "partial-pass flood", mon.counter(solver_id, "chunks_refused") - refused0,
                mon.counter(solver_id, "partial_passes"), max_partial);
  if (mon.counter(solver_id, "partial_passes") > static_cast<double>(max_partial))
    fail("partial_passes above max_partial_passes");
  if (!wait_until([&] { return mon.counter(solver_id, "partial_passes") == 0; },
                  std::chrono::seconds(chunk_timeout_s + 20)))
    fail("partial passes not expired after chunk_timeout_s");
  else
    std::printf("case %-28s %.0f incomplete passes expired after chunk_timeout_s %d\n", "chunks never complete",
                mon.counter(solver_id, "partial_passes_expired") - expired0, chunk_timeout_s);
  for (const auto& id : partial_ids)
    if (mon.ack_count(id)) fail("partial pass " + id + " was acked");

  // 5. fleet/section_profiles and fleet/vehicle_calibrations to the store.
  const auto section_ids = [&] {
    std::vector<std::string> ids;
    for (const auto& s : net.all_sections()) ids.push_back(s.section_id);
    return ids;
  }();
  const auto make_profile = [&](const std::string& id, std::uint32_t revision, std::size_t samples) {
    fleet::SectionProfile s;
    s.section_id(id);
    s.road_id(id.substr(0, id.find('/')));
    s.direction(id.find("/rev/") != std::string::npos ? "rev" : "fwd");
    s.start_m(0);
    s.end_m(100);
    s.spacing_m(0.05);
    std::vector<double> z(samples);
    for (std::size_t k = 0; k < samples; ++k) z[k] = 1e-3 * std::sin(0.01 * static_cast<double>(k));
    s.elevations_m(z);
    s.pass_spread_m(std::vector<double>(samples, 1e-4));
    s.pass_spread_rms_m(1e-4);
    s.iri_m_per_km(2.0);
    s.iso8608_class("B");
    s.n_vehicles(3);
    s.n_passes(3);
    s.vehicle_ids({"veh-01", "veh-02", "veh-03"});
    s.revision(revision);
    s.updated_unix_ns(1'800'000'000'000'000'000LL);
    return s;
  };
  // Valid state first (what a huge bbox would return): every section, 2000 samples.
  const double revisions0 = mon.counter(store_id, "revisions");
  for (const auto& id : section_ids)
    if (!profiles.write(make_profile(id, 1000, 2000))) fail("profile write failed");
  if (!wait_until([&] { return mon.counter(store_id, "revisions") >= revisions0 + section_ids.size(); }, 30s))
    fail("valid profiles not stored");
  const double rejected0 = mon.counter(store_id, "samples_rejected");
  struct SampleCase {
    std::string name;
    std::function<bool(const std::string&)> send;  // false: could not be sent
  };
  const std::string sid = section_ids.at(0);
  std::vector<SampleCase> samples{
      {"profile NaN elevation", [&](const std::string& name) { auto s = make_profile(sid, 2000, 2000); s.elevations_m()[5] = nan; return guarded_write(profiles, s, name); }},
      {"profile IRI Inf", [&](const std::string& name) { auto s = make_profile(sid, 2001, 2000); s.iri_m_per_km(inf); return guarded_write(profiles, s, name); }},
      {"profile direction", [&](const std::string& name) { auto s = make_profile(sid, 2002, 2000); s.direction("up"); return guarded_write(profiles, s, name); }},
      {"profile end < start", [&](const std::string& name) { auto s = make_profile(sid, 2003, 2000); s.end_m(-5); return guarded_write(profiles, s, name); }},
      {"profile spacing 0", [&](const std::string& name) { auto s = make_profile(sid, 2004, 2000); s.spacing_m(0); return guarded_write(profiles, s, name); }},
      {"profile spread length", [&](const std::string& name) { auto s = make_profile(sid, 2005, 2000); s.pass_spread_m({1.0}); return guarded_write(profiles, s, name); }},
      {"profile unknown section", [&](const std::string& name) { return guarded_write(profiles, make_profile("R9/fwd/99999", 1, 2000), name); }},
      {"profile 300-byte road id", [&](const std::string& name) {
         auto s = make_profile(sid, 2008, 10);
         s.road_id(std::string(300, 'R'));
         return guarded_write(profiles, s, name);
       }},
      {"profile 1 MB section id", [&](const std::string& name) { return guarded_write(profiles, make_profile(std::string(1 << 20, 'R'), 1, 10), name); }},
      {"profile 100k vehicle ids", [&](const std::string& name) {
         auto s = make_profile(sid, 2006, 10);
         s.vehicle_ids(std::vector<std::string>(100'000, "v"));
         return guarded_write(profiles, s, name);
       }},
      {"profile huge", [&](const std::string& name) {
         auto s = make_profile(sid, 2007, huge_values);
         s.pass_spread_m({});
         return guarded_write(profiles, s, name);
       }},
      {"profile huge again", [&](const std::string& name) {
         auto s = make_profile(sid, 2009, huge_values);
         s.pass_spread_m({});
         return guarded_write(profiles, s, name);
       }},
      {"calibration NaN", [&](const std::string& name) {
         fleet::VehicleCalibration c;
         c.vehicle_id("veh-01");
         c.model("sprung_mass");
         c.parameter_names({"m_kg", "k_N_per_m"});
         c.parameters({nan, 4e5});
         c.revision(1000);
         return guarded_write(calibrations, c, name);
       }},
      {"calibration lengths", [&](const std::string& name) {
         fleet::VehicleCalibration c;
         c.vehicle_id("veh-01");
         c.parameter_names({"m_kg"});
         c.parameters({1.0, 2.0});
         c.revision(1001);
         return guarded_write(calibrations, c, name);
       }},
      {"calibration no vehicle", [&](const std::string& name) {
         fleet::VehicleCalibration c;
         c.revision(1);
         return guarded_write(calibrations, c, name);
       }},
      {"calibration 1M parameters", [&](const std::string& name) {
         fleet::VehicleCalibration c;
         c.vehicle_id("veh-01");
         c.parameters(std::vector<double>(1'000'000, 1.0));
         c.parameter_names(std::vector<std::string>(1'000'000, "p"));
         c.revision(1002);
         return guarded_write(calibrations, c, name);
       }},
  };
  double sent = 0, store_rss_huge1 = 0, store_rss_huge2 = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto t0 = Clock::now();
    if (!samples[i].send(samples[i].name)) continue;
    const double want = rejected0 + ++sent;
    if (!wait_until([&] { return mon.counter(store_id, "samples_rejected") >= want; }, 60s))
      fail(samples[i].name + ": samples_rejected did not reach " + std::to_string(want));
    else
      std::printf("case %-28s rejected by the store in %.2f s (samples_rejected %.0f, store VmRSS %.1f MiB)\n",
                  samples[i].name.c_str(), std::chrono::duration<double>(Clock::now() - t0).count(), want,
                  rss_mib(store_pid));
    if (samples[i].name == "profile huge") store_rss_huge1 = rss_mib(store_pid);
    if (samples[i].name == "profile huge again") store_rss_huge2 = rss_mib(store_pid);
  }

  // 6. fleet/queries: malformed and huge; the store and the solver answer each.
  struct QueryCase {
    std::string name, kind;
    std::vector<fleet::Argument> args;
    int status;
    std::string error_part;
  };
  std::vector<fleet::Argument> many_args;
  for (int i = 0; i < 10000; ++i) many_args.push_back(arg("a" + std::to_string(i), "x"));
  const std::vector<QueryCase> qcases{
      {"bbox whole world", "bbox", {arg("min_lat", "-90"), arg("min_lon", "-180"), arg("max_lat", "90"), arg("max_lon", "180")},
       1, "max_reply_bytes"},
      {"bbox NaN", "bbox", {arg("min_lat", "nan"), arg("min_lon", "0"), arg("max_lat", "1"), arg("max_lon", "1")}, 1,
       "not a number"},
      {"bbox 1e999", "bbox", {arg("min_lat", "1e999"), arg("min_lon", "0"), arg("max_lat", "1"), arg("max_lon", "1")}, 1,
       "not a number"},
      {"bbox inverted", "bbox", {arg("min_lat", "10"), arg("min_lon", "0"), arg("max_lat", "-10"), arg("max_lon", "1")}, 1,
       "min_lat"},
      {"bbox latitude 1000", "bbox", {arg("min_lat", "0"), arg("min_lon", "0"), arg("max_lat", "1000"), arg("max_lon", "1")},
       1, "max_lat"},
      {"bbox argument missing", "bbox", {arg("min_lat", "0")}, 1, "missing"},
      {"sections (all)", "sections", {}, 1, "max_reply_bytes"},
      {"iri_above -1 (all)", "iri_above", {arg("iri_m_per_km", "-1")}, 1, "max_reply_bytes"},
      {"iri_above text", "iri_above", {arg("iri_m_per_km", "rough")}, 1, "not a number"},
      {"argument twice", "section", {arg("section_id", "a"), arg("section_id", "b")}, 1, "given twice"},
      {"10000 arguments", "section", many_args, 1, "unknown"},
      {"kind unknown", "drop_table", {}, 1, "kind"},
      {"kind empty", "", {}, 1, "kind"},
      {"kind 1 MB", std::string(1 << 20, 'k'), {}, 1, "kind"},
      {"section id 1 MB", "section", {arg("section_id", std::string(1 << 20, 's'))}, 2, "not stored"},
      {"history unknown", "history", {arg("section_id", "R9/fwd/1")}, 2, "not stored"},
      {"resolve no section", "resolve", {}, 1, "section_id"},
      {"resolve unknown section", "resolve", {arg("section_id", "R9/fwd/1")}, 2, "unknown section"},
  };
  int q = 0;
  for (const auto& c : qcases) {
    fleet::Query query;
    query.client_id("hostile");
    query.correlation_id("hostile-" + std::to_string(++q));
    query.kind(c.kind);
    query.arguments(c.args);
    const auto t0 = Clock::now();
    if (!(c.kind == "resolve" ? admin_queries : queries).write(query)) fail(c.name + ": query write failed");
    const auto r = mon.wait_reply(query.correlation_id(), 30s);
    if (!r) {
      fail(c.name + ": no reply within 30 s");
      continue;
    }
    if (r->status() != c.status || r->error().find(c.error_part) == std::string::npos) {
      fail(c.name + ": status " + std::to_string(r->status()) + " '" + r->error().substr(0, 200) + "'");
      continue;
    }
    std::printf("case %-28s status %d in %.2f s: %s\n", c.name.c_str(), r->status(),
                std::chrono::duration<double>(Clock::now() - t0).count(), r->error().substr(0, 140).c_str());
  }
  {
    // A narrow bbox still works: the first section's box.
    fleet::Query query;
    query.client_id("hostile");
    query.correlation_id("hostile-narrow");
    query.kind("section");
    query.arguments({arg("section_id", sid)});
    queries.write(query);
    const auto r = mon.wait_reply(query.correlation_id(), 30s);
    if (!r || r->status() != 0 || r->profiles().size() != 1 || r->profiles()[0].revision() != 1000)
      fail("section query after the attacks: not the stored valid profile");
    else
      std::printf("case %-28s status 0, revision %u (the hostile revisions were not stored)\n", "section still right",
                  r->profiles()[0].revision());
  }
  {
    // A burst of resolves: each answered, the waiting ones capped. 40, not more: replies
    // are keep-last 64 (a writer drops its oldest unacknowledged reply beyond that).
    const double refused_before = mon.counter(solver_id, "resolves_refused");
    std::vector<std::string> ids;
    for (int i = 0; i < 40; ++i) {
      fleet::Query query;
      query.client_id("hostile");
      query.correlation_id("hostile-resolve-" + std::to_string(i));
      query.kind("resolve");
      query.arguments({arg("section_id", sid)});
      admin_queries.write(query);
      ids.push_back(query.correlation_id());
    }
    std::size_t answered = 0, busy = 0;
    for (const auto& id : ids)
      if (auto r = mon.wait_reply(id, 20s)) {
        ++answered;
        busy += r->error().find("busy") != std::string::npos;
      }
    if (answered != ids.size()) fail("resolve burst: " + std::to_string(answered) + " of 40 answered");
    std::this_thread::sleep_for(2s);
    std::printf("case %-28s %zu of 40 answered, %zu 'busy' (resolves_refused +%.0f)\n", "40 resolves at once",
                answered, busy, mon.counter(solver_id, "resolves_refused") - refused_before);
  }

  // 7. Still up, still working, memory bounded.
  {
    fleet::Pass p = good;  // a new, valid pass: the same drive a day later
    std::string day = p.start_utc();
    day[9] = static_cast<char>(day[9] == '9' ? '8' : day[9] + 1);
    const std::int64_t shift = services::utc_to_unix_ns(day) - services::utc_to_unix_ns(p.start_utc());
    p.start_utc(day);
    p.start_unix_ns(p.start_unix_ns() + shift);
    p.pass_id(p.vehicle_id() + "@" + day);
    send_pass(p);
    expect_ack("valid pass after the attacks", p.pass_id(), true, "");
  }
  std::this_thread::sleep_for(4s);  // health period, frees
  const double solver_rss1 = rss_mib(solver_pid), store_rss1 = rss_mib(store_pid);
  std::printf("RSS after the attacks:  fleet-solver %.1f MiB (%+.1f), profile-store %.1f MiB (%+.1f); bound +%.0f MiB\n",
              solver_rss1, solver_rss1 - solver_rss0, store_rss1, store_rss1 - store_rss0, rss_bound_mb + 2 * huge_mb);
  if (!alive(solver_pid) || !running(solver_id)) fail("fleet-solver not running");
  if (!alive(store_pid) || !running(store_id)) fail("profile-store not running");
  // Fast DDS 2.9 deserializes every sample of a keyed topic once more into one object per
  // reader to compute its key (DataReaderHistory's key object), which keeps the capacity of
  // the largest sample ever received: the store (keyed profiles and calibrations) keeps up
  // to one oversized sample per topic, bounded but not given back. So its bound is
  // rss_bound + 2 x huge_mb, and a second huge sample must not add to it. The fleet-solver
  // reads the same two keyed topics (it learns revisions from them, never below the store's),
  // so the same bound holds for it.
  const double store_bound = rss_bound_mb + 2 * huge_mb;
  if (solver_rss1 - solver_rss0 > store_bound) fail("fleet-solver RSS grew beyond the bound");
  std::printf("profile-store VmRSS after the first %.0f MB profile %.1f MiB, after the second %.1f MiB (%+.1f); "
              "bound +%.0f MiB\n", huge_mb, store_rss_huge1, store_rss_huge2, store_rss_huge2 - store_rss_huge1,
              store_bound);
  if (store_rss_huge2 - store_rss_huge1 > 16) fail("profile-store RSS grows with each oversized sample");
  if (store_rss1 - store_rss0 > store_bound) fail("profile-store RSS grew beyond the bound");
  for (const char* c : {"passes_rejected", "chunks_oversized", "chunks_refused", "partial_passes_expired",
                        "passes_conflicting", "resolves_refused"})
    std::printf("fleet-solver %s %.0f\n", c, mon.counter(solver_id, c));
  for (const char* c : {"samples_rejected", "bad_queries", "errors"})
    std::printf("profile-store %s %.0f\n", c, mon.counter(store_id, c));
  if (const char* pause = std::getenv("ROADFLEET_HOSTILE_PAUSE_S")) std::this_thread::sleep_for(std::chrono::seconds(std::atoi(pause)));
  std::printf(failures ? "%d FAILURES\n" : "PASS\n", failures);
  return failures ? 1 : 0;
}
