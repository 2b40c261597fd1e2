// fleet-solver: validates and acks passes, solves sections, publishes profiles and
// calibrations (the logic: include/roadfleet/fleet_solver/solver_core.h).
//   fleet-solver --config config/services/fleet-solver.yaml [--roads R.geojson] [--state DB]
//                [--pipeline FILE] [--vehicles FILE]
// Exit codes (services/common service_main.h): 0 clean shutdown (SIGINT/SIGTERM),
// 1 runtime failure, 2 bad command line, 3 bad configuration or input file.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "roadfleet/fleet_solver/ack_gate.h"
#include "roadfleet/fleet_solver/section_share.h"
#include "roadfleet/fleet_solver/solver_core.h"
#include "roadfleet/pipeline/pipeline_config.h"
#include "roadfleet/services/peer_watch.h"
#include "roadfleet/services/service_main.h"
#include "roadfleet/transport/endpoint.h"
#include "roadfleet/vehicle/vehicle_yaml.h"

using namespace roadfleet;
using namespace roadfleet::services;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app{"roadfleet fleet-solver"};
  fs::path config_file, roads, state, pipeline, vehicles;
  app.add_option("--config", config_file, "service YAML")->required();
  app.add_option("--roads", roads, "road network GeoJSON (overrides fleet_solver.roads)");
  app.add_option("--state", state, "state SQLite file (overrides fleet_solver.state_db)");
  app.add_option("--pipeline", pipeline, "pipeline YAML (overrides fleet_solver.pipeline_config)");
  app.add_option("--vehicles", vehicles, "known vehicles YAML (overrides fleet_solver.vehicles)");

  RoadNetwork net;
  PipelineConfig pcfg;
  std::vector<Vehicle> known;
  SolverSettings settings;
  ShareBy share_by = ShareBy::kNone;
  auto configure = [&] {
    const ServiceContext ctx = load_service_context(config_file, "fleet_solver");
    keep_freed_memory_for_reuse();
    ctx.check_keys({"service_id", "roads", "pipeline_config", "vehicles", "state_db", "debounce_s",
                    "pass_window_days", "max_section_passes", "chunk_timeout_s", "min_rate_hz", "max_rate_hz", "max_samples",
                    "max_chunk_samples", "max_partial_passes", "max_partial_passes_per_vehicle", "max_partial_bytes",
                    "max_queued_bytes", "max_pending_resolves", "revision_sync_s", "share_by", "solve_threads",
                    "debounce_idle_s", "debounce_max_s", "max_batch_passes"});
    if (roads.empty()) roads = ctx.get_path("roads");
    if (roads.empty()) throw ServiceConfigError(ctx.config_path.string() + ": fleet_solver.roads: missing (or --roads)");
    net = load_road_network(roads);
    if (pipeline.empty()) pipeline = ctx.get_path("pipeline_config");
    if (!pipeline.empty()) pcfg = load_pipeline_config(pipeline);
    if (vehicles.empty()) vehicles = ctx.get_path("vehicles");
    if (!vehicles.empty()) known = load_vehicles(vehicles);
    settings.state_db = state.empty() ? ctx.get_path("state_db", "fleet-solver.sqlite") : state;
    settings.solver_id = ctx.get_string("service_id", ctx.dds.service_id("fleet_solver", "fleet-solver-1"));
    settings.debounce_s = ctx.get_double("debounce_s", 1.0);
    settings.pass_window_days = ctx.get_double("pass_window_days", 0.0);
    const long long max_section_passes = ctx.get_int("max_section_passes", 0);
    if (max_section_passes < 0)
      throw ServiceConfigError(ctx.config_path.string() + ": fleet_solver.max_section_passes: must be >= 0 (0: no cap)");
    settings.max_section_passes = static_cast<std::size_t>(max_section_passes);
    settings.chunk_timeout = std::chrono::seconds(ctx.get_int("chunk_timeout_s", 600));
    settings.limits.min_rate_hz = ctx.get_double("min_rate_hz", 100.0);
    settings.limits.max_rate_hz = ctx.get_double("max_rate_hz", 5000.0);
    settings.limits.max_samples = static_cast<std::size_t>(ctx.get_int("max_samples", 10'000'000));
    // Bounds on what hostile or broken senders can make the solver hold (README "Hostile input and load").
    const auto positive = [&](const char* key, long long fallback) {
      const long long v = ctx.get_int(key, fallback);
      if (v <= 0) throw ServiceConfigError(ctx.config_path.string() + ": fleet_solver." + key + ": must be > 0");
      return static_cast<std::size_t>(v);
    };
    settings.limits.max_chunk_samples = positive("max_chunk_samples", 1'000'000);
    settings.partial_limits.max_partial_passes = positive("max_partial_passes", 64);
    settings.partial_limits.max_partial_per_vehicle = positive("max_partial_passes_per_vehicle", 4);
    settings.partial_limits.max_partial_bytes = positive("max_partial_bytes", 256LL << 20);
    settings.max_queued_bytes = positive("max_queued_bytes", 256LL << 20);
    settings.max_pending_resolves = positive("max_pending_resolves", 16);
    settings.revision_sync_s = ctx.get_double("revision_sync_s", 3.0);
    // The fast service path (docs/decisions.md D25): solves on a pool, batched commits.
    settings.debounce_idle_s = ctx.get_double("debounce_idle_s", 0.2);
    settings.debounce_max_s = ctx.get_double("debounce_max_s", 10.0);
    const long long solve_threads = ctx.get_int("solve_threads", 0);
    if (solve_threads < 0 || solve_threads > 256)
      throw ServiceConfigError(ctx.config_path.string() + ": fleet_solver.solve_threads: expected 0 (one per hardware "
                               "thread) to 256");
    settings.solve_threads = static_cast<std::size_t>(solve_threads);
    settings.max_batch_passes = positive("max_batch_passes", 64);
    if (!(settings.revision_sync_s >= 0 && settings.revision_sync_s <= 600))
      throw ServiceConfigError(ctx.config_path.string() + ": fleet_solver.revision_sync_s: expected seconds in [0, 600]");
    try {  // several fleet-solvers share the sections (docs/decisions.md D26)
      share_by = parse_share_by(ctx.get_string("share_by", "none"));
    } catch (const std::invalid_argument& e) {
      throw ServiceConfigError(ctx.config_path.string() + ": fleet_solver.share_by: " + e.what());
    }
    return ServiceIdentity{settings.solver_id, "fleet-solver", ctx.dds, ctx.health_period};
  };

  auto run = [&](ServiceRuntime& rt) {
    const auto& participant = rt.participant();
    transport::Publisher<fleet::PassAck> acks(participant, transport::topics::kPassAcks);
    transport::Publisher<fleet::SectionProfile> profiles(participant, transport::topics::kSectionProfiles);
    transport::Publisher<fleet::VehicleCalibration> calibrations(participant, transport::topics::kVehicleCalibrations);
    transport::Publisher<fleet::QueryReply> replies(participant, transport::topics::kQueryReplies);
    std::mutex write_mu;
    // The sections and acks that are ours among the live fleet-solvers (D26).
    SectionShare share(settings.solver_id, share_by);
    if (share_by != ShareBy::kNone)
      settings.owns_section = [&share](const std::string& sid) { return share.owns_section(sid); };
    // Alone (share_by none), every resend is acked again: a resend then means a reconnect.
    const auto repeat_after = share_by == ShareBy::kNone ? std::chrono::milliseconds(0) : std::chrono::seconds(5);
    AckGate gate(
        share,
        [&](const fleet::PassAck& a) {
          std::lock_guard lk(write_mu);
          if (acks.write(a)) spdlog::info("pass {}: ack written ({})", a.pass_id(), a.accepted() ? "accepted" : "rejected");
          else spdlog::warn("ack {}: write failed", a.pass_id());
        },
        repeat_after);
    SolverOutputs outs;
    outs.ack = [&](const fleet::PassAck& a) { gate.offer(a); };
    outs.profile = [&](const fleet::SectionProfile& p) {
      std::lock_guard lk(write_mu);
      if (!profiles.write(p)) spdlog::warn("profile {}: write failed", p.section_id());
    };
    outs.calibration = [&](const fleet::VehicleCalibration& c) {
      std::lock_guard lk(write_mu);
      if (!calibrations.write(c)) spdlog::warn("calibration {}: write failed", c.vehicle_id());
    };
    outs.reply = [&](const fleet::QueryReply& r) {
      std::lock_guard lk(write_mu);
      if (!replies.write(r)) spdlog::warn("reply {}: write failed", r.correlation_id());
    };
    spdlog::info("{}: domain {}, {} roads, state {}, min {} distinct vehicles per section", settings.solver_id,
                 rt.identity().dds.domain_id, net.roads().size(), settings.state_db.string(),
                 pcfg.min_distinct_vehicles);
    SolverCore core(std::move(net), pcfg, known, settings, outs);
    // The store's transient-local state (and our own echo): revisions never go back, also
    // when the state DB was lost (solver_core.h).
    transport::Subscriber<fleet::SectionProfile> seen_profiles(
        participant, transport::topics::kSectionProfiles, [&](const fleet::SectionProfile& p) { core.on_profile_seen(p); });
    transport::Subscriber<fleet::VehicleCalibration> seen_calibrations(
        participant, transport::topics::kVehicleCalibrations,
        [&](const fleet::VehicleCalibration& c) { core.on_calibration_seen(c); });
    core.publish_calibrations();
    // The other solvers' acks: an ack held here for a pass that is theirs is dropped once seen.
    transport::Subscriber<fleet::PassAck> seen_acks(participant, transport::topics::kPassAcks,
                                                    [&](const fleet::PassAck& a) {
                                                      if (a.solver_id() != settings.solver_id) gate.seen(a.pass_id());
                                                    });
    // The live fleet-solvers: fleet/health writers of that kind, alive by DDS liveliness.
    std::optional<PeerWatch> peers;
    if (share_by != ShareBy::kNone)
      peers.emplace(participant, "fleet-solver", settings.solver_id, [&](const std::vector<std::string>& members) {
        share.set_members(members);
        gate.members_changed();
        core.on_share_changed();
      });
    transport::Subscriber<fleet::Pass> passes(participant, transport::topics::kPasses,
                                              [&](const fleet::Pass& p) { core.on_chunk(p); });
    // Admin commands (resolve) have their own topic: access control grants them to fleetctl-admin only.
    // Only the section's owner re-solves it and replies.
    transport::Subscriber<fleet::Query> queries(participant, transport::topics::kAdminQueries,
                                                [&](const fleet::Query& q) {
                                                  if (share.owns_section(argument(q, query_arg::kSectionId).value_or("")))
                                                    core.on_query(q);
                                                });
    auto& health = rt.health();
    health.set_state("running");
    bool degraded = false;
    // Acks wait for revision_sync_s too, while the other solvers are discovered (ack_gate.h).
    const auto release_at = std::chrono::steady_clock::now() +
                            std::chrono::milliseconds(share_by == ShareBy::kNone ? 0 : static_cast<long long>(
                                                                                            settings.revision_sync_s * 1000));
    bool released = share_by == ShareBy::kNone;
    if (released) gate.release();
    while (!rt.shutdown().wait_for(std::chrono::milliseconds(released ? 500 : 100))) {
      if (!released && std::chrono::steady_clock::now() >= release_at) {
        released = true;
        gate.release();
      }
      for (const auto& [name, value] : core.stats().health_counters()) health.set(name, value);
      health.set("share_members", static_cast<double>(share.members().size()));
      health.set("acks_held", static_cast<double>(gate.held()));
      health.set("acks_written", static_cast<double>(gate.written()));
      health.set("ack_repeats_suppressed", static_cast<double>(gate.repeats_suppressed()));
      if (core.degraded() != degraded) {  // storage trouble: passes are not acked until it clears
        degraded = !degraded;
        health.set_state(degraded ? "degraded" : "running");
      }
    }
    health.set_state("stopping");
    acks.wait_for_acknowledgments(std::chrono::seconds(2));
    profiles.wait_for_acknowledgments(std::chrono::seconds(2));
  };
  return run_service(app, argc, argv, configure, run);
}
