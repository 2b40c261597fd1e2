// vehicle-agent: publishes one vehicle's passes on fleet/passes and keeps each in a local
// SQLite spool until the fleet-solver acks it on fleet/pass_acks (the logic:
// include/roadfleet/vehicle_agent/agent_core.h).
//   vehicle-agent --config config/services/vehicle-agent.yaml [--vehicle-id ID]
//                 [--source DIR|FILE|simulate] [--scenario YAML] [--realtime] [--spool PATH]
//                 [--exit-when-done] [--all-vehicles] [--wheelbase-m L]
// Exit codes (services/common service_main.h): 0 done / clean shutdown, 1 runtime
// failure, 2 bad command line, 3 bad configuration or source.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "roadfleet/services/service_main.h"
#include "roadfleet/transport/endpoint.h"
#include "roadfleet/vehicle_agent/agent_core.h"
#include "roadfleet/vehicle_agent/vehicle_settings.h"

using namespace roadfleet;
using namespace roadfleet::services;
namespace fs = std::filesystem;

namespace {
std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
  return s;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"roadfleet vehicle-agent"};
  fs::path config_file, spool_path, scenario;
  std::string vehicle_id, source;
  bool realtime = false, exit_when_done = false, all_vehicles = false;
  app.add_option("--config", config_file, "service YAML")->required();
  app.add_option("--vehicle-id", vehicle_id, "this agent's vehicle (passes of other vehicles are ignored)");
  app.add_flag("--all-vehicles", all_vehicles, "publish the passes of every vehicle of the source (replay/bench)");
  app.add_option("--source", source, "fleet-pass/1 file, directory, or 'simulate'");
  app.add_option("--scenario", scenario, "scenario YAML for --source simulate");
  app.add_flag("--realtime", realtime, "publish each pass only after its duration elapsed");
  app.add_option("--spool", spool_path, "spool SQLite file");
  app.add_flag("--exit-when-done", exit_when_done, "exit once the source is exhausted and every pass acked");
  double wheelbase_m = -1;
  app.add_option("--wheelbase-m", wheelbase_m, "this vehicle's half-car wheelbase D1 + D2, m (0: unknown)");

  AgentSettings settings;
  std::vector<Pass> source_passes;
  auto configure = [&] {
    const ServiceContext ctx = load_service_context(config_file, "vehicle_agent");
    ctx.check_keys({"vehicle_id", "source", "scenario", "spool", "realtime", "exit_when_done", "max_chunk_samples",
                    "resend_interval_s", "service_id", "wheelbase_m", "spool_limit_mb"});
    if (vehicle_id.empty() && !all_vehicles) vehicle_id = ctx.get_string("vehicle_id", "");
    if (all_vehicles) vehicle_id.clear();
    if (source.empty()) source = ctx.get_string("source", "simulate");
    if (source != "simulate" && !source.empty() && fs::path(source).is_relative() && !fs::exists(source))
      source = (ctx.config_path.parent_path() / source).string();
    if (scenario.empty()) scenario = ctx.get_path("scenario");
    exit_when_done = exit_when_done || ctx.get_bool("exit_when_done", false);
    settings.vehicle_id = vehicle_id;
    settings.realtime = realtime || ctx.get_bool("realtime", false);
    const long long chunk_samples = ctx.get_int("max_chunk_samples", 60000);
    if (chunk_samples <= 0) throw ServiceConfigError("vehicle_agent.max_chunk_samples must be > 0");
    settings.max_chunk_samples = static_cast<std::size_t>(chunk_samples);
    settings.resend_interval_s = ctx.get_double("resend_interval_s", 30.0);
    const double spool_limit_mb = ctx.get_double("spool_limit_mb", 0.0);
    if (!(spool_limit_mb >= 0 && spool_limit_mb <= 1e7))
      throw ServiceConfigError(ctx.config_path.string() + ": vehicle_agent.spool_limit_mb: expected MB >= 0 (0: no limit)");
    settings.spool_limit_bytes = static_cast<std::uint64_t>(spool_limit_mb * 1e6);
    const std::string vid = vehicle_id.empty() ? "all" : vehicle_id;
    settings.agent_id = replace_all(ctx.get_string("service_id", "vehicle-agent-{vehicle_id}"), "{vehicle_id}", vid);
    if (spool_path.empty())
      spool_path = replace_all(ctx.get_path("spool", "vehicle-agent-{vehicle_id}.sqlite").string(), "{vehicle_id}", vid);
    source_passes = load_source_passes(source, vehicle_id, scenario);
    // The vehicle's own settings go with every pass (vehicle_settings.h); with
    // --all-vehicles there is no one vehicle to describe.
    if (wheelbase_m < 0) wheelbase_m = ctx.get_double("wheelbase_m", 0.0);
    VehicleSettings vehicle;
    if (wheelbase_m != 0.0) vehicle.wheelbase_m = wheelbase_m;
    validate(vehicle, config_file.string());
    if (vehicle.wheelbase_m && vehicle_id.empty())
      throw ServiceConfigError("vehicle_agent.wheelbase_m describes one vehicle: not with --all-vehicles");
    for (Pass& p : source_passes)
      if (const std::string note = apply_vehicle_settings(vehicle, p); !note.empty()) spdlog::warn("{}", note);
    return ServiceIdentity{settings.agent_id, "vehicle-agent", ctx.dds, ctx.health_period};
  };

  auto run = [&](ServiceRuntime& rt) {
    PassSpool spool(spool_path);
    transport::Publisher<fleet::Pass> pub(rt.participant(), transport::topics::kPasses);
    const std::size_t n_source = source_passes.size();
    AgentCore core(spool, std::move(source_passes), settings, [&](const fleet::Pass& chunk) { return pub.write(chunk); });
    transport::Subscriber<fleet::PassAck> acks(rt.participant(), transport::topics::kPassAcks,
                                               [&](const fleet::PassAck& a) { core.on_ack(a); });
    spdlog::info("{}: domain {}, {} source passes, spool {} ({} pending from before)", settings.agent_id,
                 rt.identity().dds.domain_id, n_source, spool_path.string(), spool.pending().size());
    auto& health = rt.health();
    health.set_state("running");
    const auto stop = [&] { return rt.shutdown().requested(); };
    bool degraded = false;
    while (!stop()) {
      AgentStatus s;
      try {
        s = core.step(AgentCore::Clock::now(), pub.matched(), stop);
      } catch (const sqlite::Error& e) {
        // The spool refused a write (disk full, read-only, I/O): what is not spooled stays
        // in the source, an ack not recorded comes again with the resend; tried every second.
        spdlog::error("{}: spool: {}", settings.agent_id, e.what());
        health.add("storage_errors");
        if (!degraded) health.set_state("degraded");
        degraded = true;
        rt.shutdown().wait_for(std::chrono::seconds(1));
        continue;
      }
      if (degraded) health.set_state("running");
      degraded = false;
      for (const auto& [name, value] : s.health_counters()) health.set(name, value);
      if (exit_when_done && s.done()) {
        spdlog::info("{}: source exhausted and every pass acked ({} accepted, {} rejected in total)", settings.agent_id,
                     s.accepted_total, s.rejected_total);
        break;
      }
      rt.shutdown().wait_for(std::chrono::milliseconds(50));
    }
    health.set_state("stopping");
    pub.wait_for_acknowledgments(std::chrono::seconds(2));
  };
  return run_service(app, argc, argv, configure, run);
}
