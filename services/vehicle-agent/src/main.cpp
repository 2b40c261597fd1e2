// vehicle-agent: publishes one vehicle's passes on fleet/passes and keeps each in a local
// SQLite spool until the fleet-solver acks it on fleet/pass_acks.
//   vehicle-agent --config config/services/vehicle-agent.yaml [--vehicle-id ID]
//                 [--source DIR|FILE|simulate] [--scenario YAML] [--realtime] [--spool PATH]
//                 [--exit-when-done] [--all-vehicles] [--wheelbase-m L]
// Resends every unacked pass when a (new) solver reader matches, and any pass unacked
// for resend_interval_s. Exit codes: 0 done / clean shutdown, 1 runtime failure, 2 bad
// command line, 3 bad configuration or source.
#include <unistd.h>

#include <deque>
#include <map>
#include <mutex>
#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "roadfleet/services/pass_convert.h"
#include "roadfleet/services/service_main.h"
#include "roadfleet/transport/endpoint.h"
#include "roadfleet/transport/shutdown.h"
#include "roadfleet/vehicle_agent/pass_spool.h"
#include "roadfleet/vehicle_agent/vehicle_settings.h"

using namespace roadfleet;
using namespace roadfleet::services;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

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
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  ServiceContext ctx;
  std::vector<Pass> source_passes;
  std::size_t chunk_samples = 60000;
  double resend_interval_s = 30.0;
  std::string agent_id;
  std::unique_ptr<PassSpool> spool;
  try {
    ctx = load_service_context(config_file, "vehicle_agent");
    ctx.check_keys({"vehicle_id", "source", "scenario", "spool", "realtime", "exit_when_done", "max_chunk_samples",
                    "resend_interval_s", "service_id", "wheelbase_m"});
    if (vehicle_id.empty() && !all_vehicles) vehicle_id = ctx.get_string("vehicle_id", "");
    if (all_vehicles) vehicle_id.clear();
    if (source.empty()) source = ctx.get_string("source", "simulate");
    if (source != "simulate" && !source.empty() && fs::path(source).is_relative() && !fs::exists(source))
      source = (ctx.config_path.parent_path() / source).string();
    if (scenario.empty()) scenario = ctx.get_path("scenario");
    realtime = realtime || ctx.get_bool("realtime", false);
    exit_when_done = exit_when_done || ctx.get_bool("exit_when_done", false);
    chunk_samples = static_cast<std::size_t>(ctx.get_int("max_chunk_samples", 60000));
    if (chunk_samples == 0) throw ServiceConfigError("vehicle_agent.max_chunk_samples must be > 0");
    resend_interval_s = ctx.get_double("resend_interval_s", 30.0);
    const std::string vid = vehicle_id.empty() ? "all" : vehicle_id;
    agent_id = replace_all(ctx.get_string("service_id", "vehicle-agent-{vehicle_id}"), "{vehicle_id}", vid);
    if (spool_path.empty())
      spool_path = replace_all(ctx.get_path("spool", "vehicle-agent-{vehicle_id}.sqlite").string(), "{vehicle_id}", vid);
    spool = std::make_unique<PassSpool>(spool_path);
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
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 3;
  }

  try {
    transport::ShutdownSignal shutdown;
    transport::Participant participant(ctx.dds);
    transport::Publisher<fleet::Pass> pub(participant, transport::topics::kPasses);
    HealthPublisher health(participant, agent_id, "vehicle-agent", ctx.health_period);
    std::mutex ack_mu;
    std::deque<fleet::PassAck> acks;
    transport::Subscriber<fleet::PassAck> ack_sub(participant, transport::topics::kPassAcks,
                                                  [&](const fleet::PassAck& a) {
                                                    if (!vehicle_id.empty() && a.vehicle_id() != vehicle_id) return;
                                                    std::lock_guard lk(ack_mu);
                                                    acks.push_back(a);
                                                  });
    spdlog::info("{}: domain {}, {} source passes, spool {} ({} pending from before)", agent_id, ctx.dds.domain_id,
                 source_passes.size(), spool_path.string(), spool->pending().size());
    health.set_state("running");

    std::size_t next_source = 0;
    auto next_release = Clock::now();
    std::size_t last_matched = 0;
    std::uint64_t epoch = 0;
    std::map<std::string, std::pair<std::uint64_t, Clock::time_point>> sent;  // pass -> (epoch, when)
    double published = 0, acked = 0, rejected = 0;
    const auto resend_after = std::chrono::duration<double>(resend_interval_s);
    int exit_code = 0;
    while (!shutdown.requested()) {
      // 1. Verdicts from the solver.
      std::deque<fleet::PassAck> got;
      {
        std::lock_guard lk(ack_mu);
        got.swap(acks);
      }
      for (const auto& a : got) {
        if (!spool->acknowledge(a.pass_id(), a.accepted(), a.reason())) continue;
        sent.erase(a.pass_id());
        if (a.accepted()) {
          ++acked;
          spdlog::info("pass {} acked by {}", a.pass_id(), a.solver_id());
        } else {
          ++rejected;
          spdlog::warn("pass {} rejected by {}: {}", a.pass_id(), a.solver_id(), a.reason());
        }
      }
      // 2. Release source passes into the spool (paced in real time if asked).
      while (next_source < source_passes.size() && Clock::now() >= next_release) {
        const Pass& p = source_passes[next_source++];
        if (spool->add(p)) spdlog::info("pass {} spooled ({} samples)", dds_pass_id(p), p.size());
        else spdlog::debug("pass {} already in the spool", dds_pass_id(p));
        if (realtime)
          next_release = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                                            static_cast<double>(p.size()) * p.sample_interval_s()));
      }
      // 3. (Re)send: a new reader matched -> everything unacked again.
      const std::size_t m = pub.matched();
      if (m > last_matched) {
        ++epoch;
        if (last_matched == 0 || m > last_matched) spdlog::info("{} reader(s) of fleet/passes matched", m);
      }
      last_matched = m;
      const auto pending = spool->pending();
      if (m > 0) {
        for (const auto& id : pending) {
          if (shutdown.requested()) break;
          auto it = sent.find(id);
          if (it != sent.end() && it->second.first == epoch && Clock::now() - it->second.second < resend_after)
            continue;
          const auto pass = spool->load(id);
          if (!pass) continue;
          bool ok = true;
          for (const auto& chunk : to_dds_chunks(*pass, agent_id, chunk_samples)) ok = pub.write(chunk) && ok;
          if (!ok) {
            spdlog::warn("pass {}: write failed, retrying later", id);
            break;
          }
          spdlog::info("pass {} {} ({} samples)", id, it != sent.end() ? "resent" : "published", pass->size());
          sent[id] = {epoch, Clock::now()};
          ++published;
        }
      }
      const auto counts = spool->counts();
      health.set("spooled", static_cast<double>(counts.pending));
      health.set("published", published);
      health.set("acked", acked);
      health.set("rejected", rejected);
      health.set("source_remaining", static_cast<double>(source_passes.size() - next_source));
      if (exit_when_done && next_source == source_passes.size() && counts.pending == 0) {
        spdlog::info("{}: source exhausted and every pass acked ({} accepted, {} rejected in total)", agent_id,
                     counts.accepted, counts.rejected);
        break;
      }
      shutdown.wait_for(std::chrono::milliseconds(50));
    }
    health.set_state("stopping");
    pub.wait_for_acknowledgments(std::chrono::seconds(2));
    return exit_code;
  } catch (const std::exception& e) {
    spdlog::error("vehicle-agent: {}", e.what());
    return 1;
  }
}
