// fleet-solver: validates and acks passes, solves sections, publishes profiles and
// calibrations (the logic: include/roadfleet/fleet_solver/solver_core.h).
//   fleet-solver --config config/services/fleet-solver.yaml [--roads R.geojson] [--state DB]
//                [--pipeline FILE] [--vehicles FILE]
// Exit codes (services/common service_main.h): 0 clean shutdown (SIGINT/SIGTERM),
// 1 runtime failure, 2 bad command line, 3 bad configuration or input file.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "roadfleet/fleet_solver/solver_core.h"
#include "roadfleet/pipeline/pipeline_config.h"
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
  auto configure = [&] {
    const ServiceContext ctx = load_service_context(config_file, "fleet_solver");
    keep_freed_memory_for_reuse();
    ctx.check_keys({"service_id", "roads", "pipeline_config", "vehicles", "state_db", "debounce_s",
                    "pass_window_days", "max_section_passes", "chunk_timeout_s", "min_rate_hz", "max_rate_hz", "max_samples",
                    "max_chunk_samples", "max_partial_passes", "max_partial_passes_per_vehicle", "max_partial_bytes",
                    "max_queued_bytes", "max_pending_resolves", "revision_sync_s", "solve_threads", "debounce_idle_s",
                    "debounce_max_s", "max_batch_passes"});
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
    return ServiceIdentity{settings.solver_id, "fleet-solver", ctx.dds, ctx.health_period};
  };

  auto run = [&](ServiceRuntime& rt) {
    const auto& participant = rt.participant();
    transport::Publisher<fleet::PassAck> acks(participant, transport::topics::kPassAcks);
    transport::Publisher<fleet::SectionProfile> profiles(participant, transport::topics::kSectionProfiles);
    transport::Publisher<fleet::VehicleCalibration> calibrations(participant, transport::topics::kVehicleCalibrations);
    transport::Publisher<fleet::QueryReply> replies(participant, transport::topics::kQueryReplies);
    std::mutex write_mu;
    SolverOutputs outs;
    outs.ack = [&](const fleet::PassAck& a) {
      std::lock_guard lk(write_mu);
      if (!acks.write(a)) spdlog::warn("ack {}: write failed", a.pass_id());
    };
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
    transport::Subscriber<fleet::Pass> passes(participant, transport::topics::kPasses,
                                              [&](const fleet::Pass& p) { core.on_chunk(p); });
    // Admin commands (resolve) have their own topic: access control grants them to fleetctl-admin only.
    transport::Subscriber<fleet::Query> queries(participant, transport::topics::kAdminQueries,
                                                [&](const fleet::Query& q) { core.on_query(q); });
    auto& health = rt.health();
    health.set_state("running");
    bool degraded = false;
    while (!rt.shutdown().wait_for(std::chrono::milliseconds(500))) {
      for (const auto& [name, value] : core.stats().health_counters()) health.set(name, value);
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
