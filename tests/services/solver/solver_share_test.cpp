// Two fleet-solver cores sharing the sections (docs/decisions.md D26), wired to each other as
// DDS would wire them (each sees the other's profiles and calibrations), without DDS. Small
// simulated campaign: 500 m road, 4 half-cars, 500 Hz (tests/services/e2e/small_scenario.yaml).
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>

#include "roadfleet/fleet_solver/section_share.h"
#include "roadfleet/fleet_solver/solver_core.h"
#include "roadfleet/pipeline/pipeline_config.h"
#include "roadfleet/scenario/scenario.h"
#include "roadfleet/services/pass_convert.h"

using namespace roadfleet;
using namespace roadfleet::services;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

const Scenario& scenario() {
  static const Scenario s = simulate_scenario(load_scenario_config(fs::path(ROADFLEET_SOURCE_DIR) /
                                                                   "tests/services/e2e/small_scenario.yaml"));
  return s;
}

struct Node {
  std::string id;
  SectionShare share;
  std::mutex mu;
  std::vector<fleet::SectionProfile> profiles;
  std::atomic<SolverCore*> peer{nullptr};  // where "DDS" delivers this node's samples
  std::unique_ptr<SolverCore> core;
  explicit Node(std::string name) : id(name), share(std::move(name), ShareBy::kSection) {}
};

void start(Node& n, const fs::path& dir) {
  SolverSettings s;
  s.state_db = dir / (n.id + ".sqlite");
  s.solver_id = n.id;
  s.debounce_s = 3.0;
  s.owns_section = [&n](const std::string& sid) { return n.share.owns_section(sid); };
  SolverOutputs o;
  o.ack = [](const fleet::PassAck&) {};
  o.profile = [&n](const fleet::SectionProfile& p) {
    {
      std::lock_guard lk(n.mu);
      n.profiles.push_back(p);
    }
    if (auto* peer = n.peer.load()) peer->on_profile_seen(p);
  };
  o.calibration = [&n](const fleet::VehicleCalibration& c) {
    if (auto* peer = n.peer.load()) peer->on_calibration_seen(c);
  };
  o.reply = [](const fleet::QueryReply&) {};
  PipelineConfig cfg = load_pipeline_config(fs::path(ROADFLEET_SOURCE_DIR) / "config/pipeline.yaml");
  n.core = std::make_unique<SolverCore>(scenario().network.network, cfg, std::vector<Vehicle>{}, s, o);
}

}  // namespace

TEST(SolverShare, EachSectionSolvedByItsOwnerAndNotAgainAfterATakeOver) {
  const fs::path dir = fs::temp_directory_path() / ("rf_solver_share_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  Node a("fleet-solver-a"), b("fleet-solver-b");
  for (Node* n : {&a, &b}) n->share.set_members({a.id, b.id});
  start(a, dir);
  start(b, dir);
  a.peer = b.core.get();
  b.peer = a.core.get();
  for (const Pass& p : scenario().passes)
    for (const auto& chunk : to_dds_chunks(p, "t", 100000)) {
      a.core->on_chunk(chunk);  // every solver stores every pass
      b.core->on_chunk(chunk);
    }
  ASSERT_TRUE(a.core->wait_idle(120s));
  ASSERT_TRUE(b.core->wait_idle(120s));
  std::map<std::string, std::string> solved_by;
  for (Node* n : {&a, &b})
    for (const auto& p : n->profiles) {
      EXPECT_TRUE(n->share.owns_section(p.section_id())) << n->id << " solved " << p.section_id();
      EXPECT_FALSE(solved_by.count(p.section_id()) && solved_by[p.section_id()] != n->id) << p.section_id();
      solved_by[p.section_id()] = n->id;
      EXPECT_EQ(p.passes_digest().size(), 16u);
    }
  std::set<std::string> owners;
  for (const auto& [sid, who] : solved_by) owners.insert(who);
  EXPECT_GE(solved_by.size(), 3u);  // the three inner sections at least
  EXPECT_EQ(owners.size(), 2u);     // both took part
  const std::size_t b_before = b.profiles.size();
  // a dies: b takes its sections, which a published from the passes b holds: nothing to solve.
  a.peer = nullptr;
  b.peer = nullptr;
  {
    // a is gone (its destructor joins its threads; nothing of it reaches b any more)
    auto dead = std::move(a.core);
  }
  b.share.set_members({b.id});
  b.core->on_share_changed();
  ASSERT_TRUE(b.core->wait_idle(120s));
  EXPECT_EQ(b.profiles.size(), b_before) << "a section solved again from the same passes";
  // A new pass on one of a's former sections: b, its owner now, solves it (revision above a's).
  std::string taken;
  std::uint32_t a_revision = 0;
  for (const auto& p : a.profiles)
    if (p.section_id() == "R1/fwd/1" || p.section_id() == "R1/fwd/2" || p.section_id() == "R1/fwd/3") {
      taken = p.section_id();
      a_revision = p.revision();
    }
  ASSERT_FALSE(taken.empty()) << "a solved no inner section";
  Pass again = scenario().passes[0];
  again.start_utc = "2026-12-01T15:00:00Z";
  for (const auto& chunk : to_dds_chunks(again, "t", 100000)) b.core->on_chunk(chunk);
  ASSERT_TRUE(b.core->wait_idle(120s));
  bool resolved = false;
  for (std::size_t i = b_before; i < b.profiles.size(); ++i)
    if (b.profiles[i].section_id() == taken) {
      resolved = true;
      EXPECT_GT(b.profiles[i].revision(), a_revision);  // learned from a's profile
    }
  EXPECT_TRUE(resolved) << taken << " not solved by its new owner after a new pass";
  b.core.reset();
  fs::remove_all(dir);
}
