// profile-store benchmark (figures, not a test; built with the benchmarks, not run by CTest):
// the real profile-store process on a private DDS domain (loopback), a stand-in solver
// publishing N section profiles of M samples, and fleetctl reading them back. Prints
//   - publish time and the time until the store has stored every one (its `revisions`
//     health counter, period 0.5 s), in sections/s;
//   - wall time of `fleetctl sections --json` (one reply holding every section) and of
//     `fleetctl show <one section> --json`, for each repetition.
//
//   profile_store_bench [--sections 1000] [--samples 400] [--reps 3] [--store EXE] [--fleetctl EXE] [--keep]
//
// Exit codes: 0 figures printed, 1 the store did not come up or store everything in time,
// or fleetctl failed, 2 bad command line.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "roadfleet.h"
#include "roadfleet/geo/road_network.h"
#include "roadfleet/transport/config.h"
#include "roadfleet/transport/endpoint.h"
#include "roadfleet/transport/names.h"

extern char** environ;

using namespace roadfleet;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

const fs::path kSource = ROADFLEET_SOURCE_DIR;
constexpr const char* kServiceId = "store-under-bench";

struct Failed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct CmdResult {
  int rc = -1;
  std::string out;
};

/// Runs fleetctl; stdout captured, stderr appended to `log`.
CmdResult run_fleetctl(const std::string& exe, const std::vector<std::string>& args, const fs::path& log) {
  std::string cmd = quote(exe);
  for (const auto& a : args) cmd += " " + quote(a);
  cmd += " 2>>" + quote(log.string());
  CmdResult r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.out.append(buf, n);
  const int st = ::pclose(p);
  r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

fleet::SectionProfile make_section(int i, std::size_t samples) {
  fleet::SectionProfile s;
  s.section_id("R1/fwd/" + std::to_string(i));
  s.road_id("R1");
  s.direction("fwd");
  s.start_m(100.0 * i);
  s.end_m(100.0 * (i + 1));
  s.spacing_m(100.0 / static_cast<double>(samples));
  std::vector<double> z(samples);
  for (std::size_t k = 0; k < z.size(); ++k) z[k] = 1e-3 * std::sin(0.05 * static_cast<double>(k) + i);
  s.elevations_m(z);
  s.pass_spread_m(std::vector<double>(samples, 1e-4));
  s.pass_spread_rms_m(1e-4);
  s.iri_m_per_km(1.0 + 0.001 * i);
  s.iso8608_class("B");
  s.n_vehicles(3);
  s.n_passes(5);
  s.vehicle_ids({"veh-01", "veh-02", "veh-03"});
  s.revision(1);
  s.updated_unix_ns(1'800'000'000'000'000'000LL);
  return s;
}

/// Waits until the store's health (transient-local) reports `running` and counter == value.
bool wait_health(const transport::Participant& p, const std::string& counter, double value,
                 std::chrono::milliseconds timeout) {
  std::mutex m;
  double seen = -1;
  std::string state;
  transport::Subscriber<fleet::Health> sub(p, transport::topics::kHealth, [&](const fleet::Health& h) {
    if (h.service_id() != kServiceId) return;
    std::lock_guard lk(m);
    state = h.state();
    for (const auto& c : h.counters())
      if (c.name() == counter) seen = c.value();
  });
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    {
      std::lock_guard lk(m);
      if (state == "running" && seen == value) return true;
    }
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

class StoreProcess {
 public:
  StoreProcess(const std::string& exe, const fs::path& config, const fs::path& log) {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    std::vector<std::string> args{exe, "--config", config.string()};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int rc = posix_spawn(&pid_, exe.c_str(), &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) throw Failed("cannot start " + exe + ": " + std::strerror(rc));
  }
  ~StoreProcess() {
    ::kill(pid_, SIGTERM);
    int st = 0;
    for (int i = 0; i < 200 && ::waitpid(pid_, &st, WNOHANG) != pid_; ++i) std::this_thread::sleep_for(50ms);
    if (::kill(pid_, 0) == 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &st, 0);
    }
  }

 private:
  pid_t pid_ = -1;
};

double seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

void bench(int n, std::size_t samples, int reps, const std::string& store_exe, const std::string& fleetctl,
           const fs::path& dir) {
  const int domain = (static_cast<int>(::getpid()) + 97) % 230;
  ::setenv("ROADFLEET_DDS_DOMAIN", std::to_string(domain).c_str(), 1);
  // A road long enough for every section (the store checks sections against the network).
  const RoadNetwork net =
      generate_road_network({smooth_curved_road_spec("R1", {53.3, -6.22}, 90.0, 100.0 * n)}).network;
  save_road_network(dir / "roads.geojson", net);
  std::ofstream(dir / "profile-store.yaml") << "dds_config: " << (kSource / "config/dds/dds.yaml").string() << "\n"
                                            << "log_level: warn\nhealth_period_s: 0.5\n"
                                            << "profile_store:\n  service_id: " << kServiceId << "\n"
                                            << "  db_path: profiles.sqlite\n  roads: roads.geojson\n";
  auto dds = transport::DdsConfig::load(kSource / "config/dds/dds.yaml");
  dds.apply_env_overrides();
  std::printf("profile-store bench: %d sections of %zu samples, DDS domain %d, work dir %s\n", n, samples, domain,
              dir.c_str());
  StoreProcess store(store_exe, dir / "profile-store.yaml", dir / "store.log");
  transport::Participant solver(dds);
  if (!wait_health(solver, "profiles_stored", 0, 20s)) throw Failed("the store did not come up within 20 s");
  transport::Publisher<fleet::SectionProfile> pub(solver, transport::topics::kSectionProfiles);
  if (!pub.wait_for_matched(1, 10s)) throw Failed("the store's reader did not match within 10 s");
  std::vector<fleet::SectionProfile> v;
  for (int i = 0; i < n; ++i) v.push_back(make_section(i, samples));
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& s : v)
    if (!pub.write(s)) throw Failed("write of " + s.section_id() + " failed");
  const auto t1 = std::chrono::steady_clock::now();
  if (!wait_health(solver, "revisions", n, 300s)) throw Failed("not every section stored within 300 s");
  const auto t2 = std::chrono::steady_clock::now();
  std::printf("publish: %.3f s; all stored after %.3f s: %.0f sections/s (health period 0.5 s)\n", seconds(t0, t1),
              seconds(t0, t2), n / seconds(t0, t2));
  const fs::path log = dir / "fleetctl.log";
  const std::string one = "R1/fwd/" + std::to_string(n / 2);
  for (int rep = 0; rep < reps; ++rep) {
    const auto a = std::chrono::steady_clock::now();
    const auto r = run_fleetctl(fleetctl, {"sections", "--json"}, log);
    const auto b = std::chrono::steady_clock::now();
    if (r.rc != 0) throw Failed("fleetctl sections exited with " + std::to_string(r.rc) + " (" + log.string() + ")");
    const auto r2 = run_fleetctl(fleetctl, {"show", one, "--json"}, log);
    const auto c = std::chrono::steady_clock::now();
    if (r2.rc != 0) throw Failed("fleetctl show exited with " + std::to_string(r2.rc) + " (" + log.string() + ")");
    std::printf("fleetctl sections --json: %zu sections, %.1f MB, %.3f s; show %s: %.3f s\n",
                nlohmann::json::parse(r.out).size(), static_cast<double>(r.out.size()) / 1e6, seconds(a, b),
                one.c_str(), seconds(b, c));
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"profile-store benchmark: ingest of section profiles and query wall times through fleetctl"};
  int n = 1000, reps = 3;
  std::size_t samples = 400;
  std::string store_exe = PROFILE_STORE_EXE, fleetctl = FLEETCTL_EXE;
  bool keep = false;
  app.add_option("--sections", n, "section profiles published")->check(CLI::Range(1, 100000));
  app.add_option("--samples", samples, "samples per profile")->check(CLI::Range(2, 100000));
  app.add_option("--reps", reps, "repetitions of the fleetctl queries")->check(CLI::Range(1, 100));
  app.add_option("--store", store_exe, "profile-store executable");
  app.add_option("--fleetctl", fleetctl, "fleetctl executable");
  app.add_flag("--keep", keep, "keep the work directory (store database and logs)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help: 0
  }
  const fs::path dir = fs::temp_directory_path() / ("roadfleet_store_bench_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  int rc = 0;
  try {
    bench(n, samples, reps, store_exe, fleetctl, dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "profile_store_bench: %s (logs in %s)\n", e.what(), dir.c_str());
    keep = true;
    rc = 1;
  }
  if (!keep) fs::remove_all(dir);
  return rc;
}
