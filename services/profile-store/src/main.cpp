// profile-store: persists every section-profile and calibration revision from DDS in
// SQLite, republishes the latest state (transient-local, keep-last 1) so late joiners get
// every section at once, and answers fleet/queries. Thin: the work is in libs/store,
// store_core.h and query_handler.h.
//
//   profile-store --config config/services/profile-store.yaml [--dds FILE] [--db PATH] [--roads FILE]
//
// Config (service YAML, see services/common service_main.h; paths relative to the file):
//   dds_config: ../dds/dds.yaml
//   log_level: info
//   health_period_s: 2
//   profile_store:
//     service_id: profile-store-1   # default: dds.yaml services.profile_store, else "profile-store"
//     db_path: ../../var/profile-store.sqlite     # required
//     roads: ""                     # GeoJSON road network: section bounding boxes for bbox queries
//     republish_on_start: true
//     share_queries: true           # several stores: each answers the queries rendezvous hashing of
//                                   # the correlation id gives it among the live stores (D26)
//     max_profile_samples, max_vehicle_ids, max_parameters, max_id_bytes, max_reply_bytes,
//     max_queued: what the store accepts from the network (store_core.h StoreLimits)
// Exit codes (service_main.h): 0 clean shutdown, 1 runtime failure (also a store file
// that cannot be opened), 2 bad command line, 3 bad configuration.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <optional>

#include "roadfleet/profile_store/store_core.h"
#include "roadfleet/services/peer_watch.h"
#include "roadfleet/services/rendezvous.h"
#include "roadfleet/services/service_main.h"
#include "roadfleet/transport/endpoint.h"

namespace fs = std::filesystem;
using namespace roadfleet;
using namespace roadfleet::services;
using namespace std::chrono_literals;

int main(int argc, char** argv) {
  CLI::App app{"profile-store - persists roadfleet section profiles and calibrations, answers queries"};
  fs::path config_file, dds_file, db, roads_file;
  std::string log_level;
  app.add_option("--config", config_file, "service YAML (config/services/profile-store.yaml)")->required();
  app.add_option("--dds", dds_file, "DDS config YAML (overrides the service YAML's dds_config)");
  app.add_option("--db", db, "SQLite file (overrides profile_store.db_path)");
  app.add_option("--roads", roads_file, "road network GeoJSON (overrides profile_store.roads)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error (overrides log_level)");

  std::optional<RoadNetwork> network;
  bool republish_on_start = true;
  bool share_queries = true;
  profile_store::StoreLimits limits;
  auto configure = [&] {
    ServiceContext ctx = load_service_context(config_file, "profile_store");
    ctx.check_keys({"service_id", "db_path", "roads", "republish_on_start", "max_profile_samples", "max_vehicle_ids",
                    "max_parameters", "max_id_bytes", "max_reply_bytes", "max_queued", "share_queries"});
    const auto positive = [&](const char* key, std::size_t fallback) {
      const long long v = ctx.get_int(key, static_cast<long long>(fallback));
      if (v <= 0) throw ServiceConfigError(ctx.config_path.string() + ": profile_store." + key + ": must be > 0");
      return static_cast<std::size_t>(v);
    };
    limits.max_profile_samples = positive("max_profile_samples", limits.max_profile_samples);
    limits.max_vehicle_ids = positive("max_vehicle_ids", limits.max_vehicle_ids);
    limits.max_parameters = positive("max_parameters", limits.max_parameters);
    limits.max_id_bytes = positive("max_id_bytes", limits.max_id_bytes);
    limits.max_reply_bytes = positive("max_reply_bytes", limits.max_reply_bytes);
    limits.max_queued = positive("max_queued", limits.max_queued);
    if (!log_level.empty()) set_log_level(log_level);
    if (!dds_file.empty()) {
      ctx.dds = transport::DdsConfig::load(dds_file);
      ctx.dds.apply_env_overrides();
    }
    const std::string service_id = ctx.get_string("service_id", ctx.dds.service_id("profile_store", "profile-store"));
    if (db.empty()) db = ctx.get_path("db_path");
    if (db.empty()) throw ServiceConfigError(ctx.config_path.string() + ": profile_store.db_path: missing (or give --db)");
    if (roads_file.empty()) roads_file = ctx.get_path("roads");
    republish_on_start = ctx.get_bool("republish_on_start", true);
    share_queries = ctx.get_bool("share_queries", true);
    if (!roads_file.empty()) {
      try {
        network = load_road_network(roads_file);
      } catch (const std::exception& e) {
        throw ServiceConfigError(ctx.config_path.string() + ": profile_store.roads: " + e.what());
      }
    }
    return ServiceIdentity{service_id, "profile-store", ctx.dds, ctx.health_period};
  };

  auto run = [&](ServiceRuntime& rt) {
    const std::string& service_id = rt.identity().service_id;
    if (db.has_parent_path()) fs::create_directories(db.parent_path());
    StoreOptions store_options;
    store_options.check_integrity = true;  // damaged pages fail at start, naming the file
    ProfileStore store(db, store_options);
    const auto c0 = store.counts();
    spdlog::info("{}: store {} (schema v{}): {} sections, {} revisions, {} vehicles; roads: {}", service_id,
                 db.string(), store.schema_version(), c0.sections, c0.section_revisions, c0.vehicles,
                 network ? roads_file.string() : std::string("none (bbox only from stored boxes)"));
    const auto& participant = rt.participant();
    transport::Publisher<fleet::SectionProfile> profiles_out(participant, transport::topics::kSectionProfiles);
    transport::Publisher<fleet::VehicleCalibration> calibrations_out(participant,
                                                                     transport::topics::kVehicleCalibrations);
    transport::Publisher<fleet::QueryReply> replies_out(participant, transport::topics::kQueryReplies);
    profile_store::StoreCore core(store, std::move(network), service_id,
                                  {[&](const fleet::SectionProfile& s) { return profiles_out.write(s); },
                                   [&](const fleet::VehicleCalibration& c) { return calibrations_out.write(c); },
                                   [&](const fleet::QueryReply& r) { return replies_out.write(r); }},
                                  limits);
    core.fill_missing_bboxes();
    if (republish_on_start) spdlog::info("{}: republished {} stored samples", service_id, core.republish());
    auto& health = rt.health();
    const auto report = [&] {
      for (const auto& [name, value] : core.counters().health_counters()) health.set(name, value);
    };
    report();

    transport::Subscriber<fleet::SectionProfile> profiles_in(participant, transport::topics::kSectionProfiles,
                                                             [&](const fleet::SectionProfile& s) { core.push(s); });
    transport::Subscriber<fleet::VehicleCalibration> calibrations_in(
        participant, transport::topics::kVehicleCalibrations, [&](const fleet::VehicleCalibration& c) { core.push(c); });
    // Replicas (D26): every store holds every revision; each answers the queries whose
    // correlation id hashes to it among the live stores (fleet/health liveliness).
    std::optional<PeerWatch> peers;
    if (share_queries) peers.emplace(participant, "profile-store", service_id);
    std::atomic<std::uint64_t> queries_left{0};
    transport::Subscriber<fleet::Query> queries_in(participant, transport::topics::kQueries, [&](const fleet::Query& q) {
      if (peers && rendezvous_owner(q.correlation_id(), peers->peers().members()) != service_id) {
        ++queries_left;  // another store's
        return;
      }
      core.push(q);
    });
    health.set_state("running");
    spdlog::info("{}: running on DDS domain {} ({})", service_id, rt.identity().dds.domain_id,
                 rt.identity().dds.participant_profile);
    bool degraded = false;
    while (!rt.shutdown().requested()) {
      if (core.process_next(200ms) || core.degraded() != degraded) report();
      if (peers) {
        health.set("share_members", static_cast<double>(peers->peers().members().size()));
        health.set("queries_left_to_others", static_cast<double>(queries_left.load()));
      }
      if (core.degraded() != degraded) {  // samples the file refused wait in memory (store_core.h)
        degraded = !degraded;
        health.set_state(degraded ? "degraded" : "running");
      }
    }
    if (degraded) spdlog::error("{}: {} samples not stored at shutdown", service_id, core.counters().unstored);
  };
  return run_service(app, argc, argv, configure, run);
}
