// The real profile-store and fleetctl processes on a private DDS domain (loopback):
// sections published by a stand-in solver are stored, listed and shown by fleetctl;
// after the publisher is gone and the store restarted, the state survived and a
// late-joining subscriber gets every section at once; bad queries get status 1.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <map>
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
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

const fs::path kSource = ROADFLEET_SOURCE_DIR;
constexpr int kSections = 12;  // > Fast DDS's default of 10 instances

template <class Pred>
bool wait_until(Pred pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(20ms);
  }
  return true;
}

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct CmdResult {
  int rc = -1;
  std::string out;
};

// Runs fleetctl with the given arguments; stdout captured, stderr appended to `log`.
CmdResult fleetctl(const std::vector<std::string>& args, const fs::path& log) {
  std::string cmd = quote(FLEETCTL_EXE);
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

fleet::SectionProfile make_section(int i, std::uint32_t revision) {
  fleet::SectionProfile s;
  s.section_id("R1/fwd/" + std::to_string(i));
  s.road_id("R1");
  s.direction("fwd");
  s.start_m(100.0 * i);
  s.end_m(100.0 * (i + 1));
  s.spacing_m(0.5);
  std::vector<double> z(200), spread(200, 1e-4);
  for (std::size_t k = 0; k < z.size(); ++k) z[k] = 1e-3 * std::sin(0.1 * static_cast<double>(k) + i) * revision;
  s.elevations_m(z);
  s.pass_spread_m(spread);
  s.pass_spread_rms_m(1e-4);
  s.iri_m_per_km(1.0 + 0.5 * i + (revision - 1) * 10.0);
  s.iso8608_class("B");
  s.n_vehicles(3);
  s.n_passes(5 * revision);
  s.vehicle_ids({"veh-01", "veh-02", "veh-03"});
  s.revision(revision);
  s.updated_unix_ns(1'800'000'000'000'000'000LL + revision);
  return s;
}

class ProfileStoreProcess : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = (static_cast<int>(::getpid()) + 97) % 230;
    ::setenv("ROADFLEET_DDS_DOMAIN", std::to_string(domain_).c_str(), 1);
    dir_ = fs::temp_directory_path() / ("roadfleet_store_proc_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // 1.2 km road: 12 sections per direction.
    net_ = generate_road_network({smooth_curved_road_spec("R1", {53.3, -6.22}, 90.0, 1200.0)}).network;
    save_road_network(dir_ / "roads.geojson", net_);
    std::ofstream(dir_ / "profile-store.yaml") << "dds_config: " << (kSource / "config/dds/dds.yaml").string() << "\n"
                                               << "log_level: info\nhealth_period_s: 0.5\n"
                                               << "profile_store:\n  service_id: store-under-test\n"
                                               << "  db_path: db/profiles.sqlite\n  roads: roads.geojson\n";
    dds_ = transport::DdsConfig::load(kSource / "config/dds/dds.yaml");
    dds_.apply_env_overrides();
    ASSERT_EQ(dds_.domain_id, domain_);
  }
  void TearDown() override {
    stop_store();
    if (!HasFailure()) fs::remove_all(dir_);
    else std::cerr << "logs kept in " << dir_ << "\n";
  }

  void start_store() {
    const std::string exe = PROFILE_STORE_EXE, cfg = (dir_ / "profile-store.yaml").string();
    const std::string log = (dir_ / "store.log").string();
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    std::vector<std::string> args{exe, "--config", cfg};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ASSERT_EQ(posix_spawn(&pid_, exe.c_str(), &fa, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&fa);
  }
  /// SIGTERM and wait; returns the exit status (or -1).
  int stop_store() {
    if (pid_ <= 0) return -1;
    ::kill(pid_, SIGTERM);
    int st = 0;
    for (int i = 0; i < 200; ++i) {  // 10 s
      if (::waitpid(pid_, &st, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
      }
      std::this_thread::sleep_for(50ms);
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, &st, 0);
    pid_ = -1;
    return -1;
  }

  int domain_ = 0;
  fs::path dir_;
  RoadNetwork net_;
  transport::DdsConfig dds_;
  pid_t pid_ = -1;
};

// Waits for the store's health with a counter at a value (health is transient-local).
bool wait_health(const transport::Participant& p, const std::string& counter, double value,
                 std::chrono::milliseconds timeout) {
  std::mutex m;
  double seen = -1;
  std::string state;
  transport::Subscriber<fleet::Health> sub(p, transport::topics::kHealth, [&](const fleet::Health& h) {
    if (h.service_id() != "store-under-test") return;
    std::lock_guard lk(m);
    state = h.state();
    for (const auto& c : h.counters())
      if (c.name() == counter) seen = c.value();
  });
  return wait_until(
      [&] {
        std::lock_guard lk(m);
        return state == "running" && seen == value;
      },
      timeout);
}

}  // namespace

TEST_F(ProfileStoreProcess, StoresListsShowsSurvivesRestartAndRepublishes) {
  const fs::path log = dir_ / "fleetctl.log";
  start_store();
  {
    transport::Participant solver(dds_);
    ASSERT_TRUE(wait_health(solver, "profiles_stored", 0, 20s)) << "store did not come up";
    transport::Publisher<fleet::SectionProfile> pub(solver, transport::topics::kSectionProfiles);
    transport::Publisher<fleet::VehicleCalibration> cal(solver, transport::topics::kVehicleCalibrations);
    ASSERT_TRUE(pub.wait_for_matched(1, 10s));
    for (int i = 0; i < kSections; ++i) ASSERT_TRUE(pub.write(make_section(i, 1)));
    // A newer revision of section 3, then a stale one (ignored by the store). Each is
    // acknowledged first: a keep-last 1 writer replaces an instance's unsent sample.
    ASSERT_TRUE(pub.wait_for_acknowledgments(10s));
    ASSERT_TRUE(pub.write(make_section(3, 2)));
    ASSERT_TRUE(pub.wait_for_acknowledgments(10s));
    ASSERT_TRUE(pub.write(make_section(3, 1)));
    auto bad = make_section(20, 1);
    bad.direction("sideways");  // rejected, counted, no crash
    ASSERT_TRUE(pub.write(bad));
    for (const char* id : {"veh-01", "veh-02"}) {
      fleet::VehicleCalibration c;
      c.vehicle_id(id);
      c.model("sprung_mass");
      c.parameter_names({"m_kg", "k_N_per_m"});
      c.parameters({1000.0, 4.0e5});
      c.n_sections(kSections);
      c.objective(0.02);
      c.revision(1);
      ASSERT_TRUE(cal.write(c));
    }
    ASSERT_TRUE(pub.wait_for_acknowledgments(10s));
    ASSERT_TRUE(wait_health(solver, "revisions", kSections + 1, 20s));
    ASSERT_TRUE(wait_health(solver, "calibration_revisions", 2, 10s));
    ASSERT_TRUE(wait_health(solver, "errors", 1, 10s));

    // fleetctl sections --json: every section, latest revisions.
    auto r = fleetctl({"sections", "--json"}, log);
    ASSERT_EQ(r.rc, 0) << r.out;
    auto j = json::parse(r.out);
    ASSERT_EQ(j.size(), static_cast<std::size_t>(kSections));
    EXPECT_EQ(j[0]["section_id"], "R1/fwd/0");
    EXPECT_EQ(j[11]["section_id"], "R1/fwd/11");  // chainage order
    EXPECT_EQ(j[3]["revision"], 2);
    EXPECT_DOUBLE_EQ(j[3]["iri_m_per_km"].get<double>(), make_section(3, 2).iri_m_per_km());
    EXPECT_DOUBLE_EQ(j[5]["iri_m_per_km"].get<double>(), 3.5);

    // Filters: IRI above 5.5 -> sections 10, 11 (6.0, 6.5) and 3 (revision 2: 12.5).
    r = fleetctl({"sections", "--iri-above", "5.5", "--json"}, log);
    ASSERT_EQ(r.rc, 0);
    EXPECT_EQ(json::parse(r.out).size(), 3u);
    // Bounding box of section 6's geometry (set by the store from roads.geojson).
    const auto s6 = *net_.find_section("R1/fwd/6");
    const auto a = point_at_chainage(net_.roads()[0], s6.start_m + 30), b = point_at_chainage(net_.roads()[0], s6.start_m + 70);
    char bbox[128];
    std::snprintf(bbox, sizeof bbox, "%.9f,%.9f,%.9f,%.9f", std::min(a.lat_deg, b.lat_deg), std::min(a.lon_deg, b.lon_deg),
                  std::max(a.lat_deg, b.lat_deg), std::max(a.lon_deg, b.lon_deg));
    r = fleetctl({"sections", "--bbox", bbox, "--json"}, log);
    ASSERT_EQ(r.rc, 0) << r.out;
    j = json::parse(r.out);
    ASSERT_EQ(j.size(), 1u) << r.out;
    EXPECT_EQ(j[0]["section_id"], "R1/fwd/6");

    // show: the profile itself, bit-exact; history: both revisions.
    r = fleetctl({"show", "R1/fwd/3", "--json"}, log);
    ASSERT_EQ(r.rc, 0);
    j = json::parse(r.out);
    EXPECT_EQ(j["revision"], 2);
    EXPECT_EQ(j["elevations_m"].get<std::vector<double>>(), make_section(3, 2).elevations_m());
    r = fleetctl({"show", "R1/fwd/3", "--history", "--json"}, log);
    ASSERT_EQ(r.rc, 0);
    EXPECT_EQ(json::parse(r.out).size(), 2u);
    r = fleetctl({"show", "R1/fwd/7"}, log);  // human format
    ASSERT_EQ(r.rc, 0);
    EXPECT_NE(r.out.find("IRI            4.500 m/km"), std::string::npos) << r.out;
    // Not found -> exit 1 with a message.
    r = fleetctl({"show", "R1/fwd/99"}, log);
    EXPECT_EQ(r.rc, 1);

    r = fleetctl({"vehicles", "--json"}, log);
    ASSERT_EQ(r.rc, 0);
    j = json::parse(r.out);
    ASSERT_EQ(j.size(), 2u);
    EXPECT_DOUBLE_EQ(j[1]["parameters"]["k_N_per_m"].get<double>(), 4.0e5);

    // status: the store with its counters.
    r = fleetctl({"status", "--json", "--timeout", "3"}, log);
    ASSERT_EQ(r.rc, 0);
    j = json::parse(r.out);
    bool found = false;
    for (const auto& s : j)
      if (s["service_id"] == "store-under-test") {
        found = true;
        EXPECT_EQ(s["service_kind"], "profile-store");
        EXPECT_EQ(s["counters"]["profiles_stored"].get<double>(), kSections);
      }
    EXPECT_TRUE(found) << r.out;

    // export: CSVs, GeoJSON with the roads.
    r = fleetctl({"export", "--out", (dir_ / "export").string(), "--roads", (dir_ / "roads.geojson").string()}, log);
    ASSERT_EQ(r.rc, 0) << r.out;
    std::ifstream csv(dir_ / "export/sections.csv");
    std::string line;
    int rows = 0;
    while (std::getline(csv, line)) ++rows;
    EXPECT_EQ(rows, kSections + 1);
    EXPECT_TRUE(fs::exists(dir_ / "export/profiles/R1_fwd_3.csv"));
    EXPECT_TRUE(fs::exists(dir_ / "export/vehicles.csv"));
    std::ifstream svg(dir_ / "export/plots/R1_fwd_3.svg");
    const std::string svg_text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
    EXPECT_NE(svg_text.find("<svg"), std::string::npos);
    const auto geo = json::parse(std::ifstream(dir_ / "export/sections.geojson"));
    EXPECT_EQ(geo["features"].size(), static_cast<std::size_t>(kSections));

    // A query with a bad argument: status 1 naming it.
    std::mutex m;
    std::condition_variable cv;
    std::vector<fleet::QueryReply> replies;
    transport::Subscriber<fleet::QueryReply> rsub(solver, transport::topics::kQueryReplies, [&](const fleet::QueryReply& q) {
      std::lock_guard lk(m);
      if (q.client_id() == "process-test") replies.push_back(q);
      cv.notify_all();
    });
    transport::Publisher<fleet::Query> qpub(solver, transport::topics::kQueries);
    ASSERT_TRUE(qpub.wait_for_matched(1, 10s));
    ASSERT_TRUE(rsub.wait_for_matched(1, 10s));
    fleet::Query q;
    q.client_id("process-test");
    q.kind("iri_above");
    fleet::Argument arg;
    arg.name("iri_m_per_km");
    arg.value("rough");
    q.arguments({arg});
    bool got = false;
    for (int attempt = 0; attempt < 10 && !got; ++attempt) {
      q.correlation_id("bad-" + std::to_string(attempt));
      ASSERT_TRUE(qpub.write(q));
      std::unique_lock lk(m);
      got = cv.wait_for(lk, 1s, [&] { return !replies.empty(); });
    }
    ASSERT_TRUE(got);
    std::lock_guard lk(m);
    EXPECT_EQ(replies[0].status(), 1);
    EXPECT_NE(replies[0].error().find("'iri_m_per_km'"), std::string::npos) << replies[0].error();
  }  // the stand-in solver leaves: only the store holds the state now

  EXPECT_EQ(stop_store(), 0) << "store did not exit cleanly on SIGTERM";
  start_store();
  transport::Participant late(dds_);
  std::mutex m;
  std::map<std::string, fleet::SectionProfile> got;
  std::map<std::string, fleet::VehicleCalibration> cals;
  transport::Subscriber<fleet::SectionProfile> sub(late, transport::topics::kSectionProfiles,
                                                   [&](const fleet::SectionProfile& s) {
                                                     std::lock_guard lk(m);
                                                     got[s.section_id()] = s;
                                                   });
  transport::Subscriber<fleet::VehicleCalibration> csub(late, transport::topics::kVehicleCalibrations,
                                                        [&](const fleet::VehicleCalibration& c) {
                                                          std::lock_guard lk(m);
                                                          cals[c.vehicle_id()] = c;
                                                        });
  ASSERT_TRUE(wait_until(
      [&] {
        std::lock_guard lk(m);
        return got.size() == static_cast<std::size_t>(kSections) && cals.size() == 2;
      },
      20s))
      << "late joiner got " << got.size() << " sections";
  {
    std::lock_guard lk(m);
    for (int i = 0; i < kSections; ++i) {
      const auto want = make_section(i, i == 3 ? 2 : 1);
      const auto& s = got.at(want.section_id());
      EXPECT_EQ(s.revision(), want.revision());
      EXPECT_EQ(s.elevations_m(), want.elevations_m());
      EXPECT_DOUBLE_EQ(s.iri_m_per_km(), want.iri_m_per_km());
    }
  }
  const auto r = fleetctl({"sections", "--json"}, log);
  ASSERT_EQ(r.rc, 0);
  EXPECT_EQ(json::parse(r.out).size(), static_cast<std::size_t>(kSections));
  EXPECT_EQ(stop_store(), 0);
}

// Configuration errors stop the store at once with exit 3 (bad configuration) and a message
// naming the key or file; a store file that cannot be opened is a runtime failure (exit 1).
TEST_F(ProfileStoreProcess, BadConfigurationIsAClearError) {
  auto run = [&](const std::string& yaml, const std::vector<std::string>& extra = {}) {
    std::ofstream(dir_ / "bad.yaml") << "dds_config: " << (kSource / "config/dds/dds.yaml").string() << "\n" << yaml;
    std::string cmd = quote(PROFILE_STORE_EXE) + " --config " + quote((dir_ / "bad.yaml").string());
    for (const auto& e : extra) cmd += " " + quote(e);
    cmd += " 2>&1";
    CmdResult r;
    FILE* p = ::popen(cmd.c_str(), "r");
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.out.append(buf, n);
    const int st = ::pclose(p);
    r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return r;
  };
  auto r = run("profile_store:\n  db_pth: x.sqlite\n");
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.out.find("profile_store.db_pth: unknown key"), std::string::npos) << r.out;
  r = run("profile_store:\n  roads: \"\"\n");
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.out.find("db_path: missing"), std::string::npos) << r.out;
  r = run("log_level: loud\nprofile_store:\n  db_path: x.sqlite\n");
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.out.find("log_level 'loud'"), std::string::npos) << r.out;
  r = run("profile_store:\n  db_path: x.sqlite\n  roads: nowhere.geojson\n");
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.out.find("nowhere.geojson"), std::string::npos) << r.out;
  // A file that is not a database.
  std::ofstream(dir_ / "junk.sqlite") << std::string(5000, 'x');
  r = run("profile_store:\n  db_path: junk.sqlite\n");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("not a roadfleet profile store"), std::string::npos) << r.out;
}
