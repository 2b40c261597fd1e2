// profile-store: persists every section-profile and calibration revision from DDS in
// SQLite, republishes the latest state (transient-local, keep-last 1) so late joiners get
// every section at once, and answers fleet/queries. Thin: the work is in libs/store and
// query_handler.cpp.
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
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <condition_variable>
#include <deque>
#include <iostream>
#include <mutex>
#include <variant>

#include "roadfleet/profile_store/query_handler.h"
#include "roadfleet/services/service_main.h"
#include "roadfleet/services/store_records.h"
#include "roadfleet/store/profile_store.h"
#include "roadfleet/transport/participant.h"
#include "roadfleet/transport/shutdown.h"

namespace fs = std::filesystem;
using namespace roadfleet;
using namespace std::chrono_literals;

namespace {

using Item = std::variant<fleet::SectionProfile, fleet::VehicleCalibration, fleet::Query>;

// Samples from the listener threads, handled one at a time by the main thread (SQLite and
// the writers are used from one thread; listener callbacks stay short).
class WorkQueue {
 public:
  void push(Item item) {
    {
      std::lock_guard lk(mu_);
      items_.push_back(std::move(item));
    }
    cv_.notify_one();
  }
  std::optional<Item> pop(std::chrono::milliseconds timeout) {
    std::unique_lock lk(mu_);
    if (!cv_.wait_for(lk, timeout, [&] { return !items_.empty(); })) return std::nullopt;
    Item it = std::move(items_.front());
    items_.pop_front();
    return it;
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Item> items_;
};

struct Options {
  fs::path config, dds, db, roads;
  std::string log_level;
};

int run(const Options& opt) {
  transport::ShutdownSignal shutdown;
  auto ctx = services::load_service_context(opt.config, "profile_store");
  ctx.check_keys({"service_id", "db_path", "roads", "republish_on_start"});
  if (!opt.log_level.empty()) services::set_log_level(opt.log_level);
  if (!opt.dds.empty()) {
    ctx.dds = transport::DdsConfig::load(opt.dds);
    ctx.dds.apply_env_overrides();
  }
  const std::string service_id = ctx.get_string("service_id", ctx.dds.service_id("profile_store", "profile-store"));
  const fs::path db = !opt.db.empty() ? opt.db : ctx.get_path("db_path");
  if (db.empty())
    throw services::ServiceConfigError(ctx.config_path.string() + ": profile_store.db_path: missing (or give --db)");
  const fs::path roads_file = !opt.roads.empty() ? opt.roads : ctx.get_path("roads");
  const bool republish_on_start = ctx.get_bool("republish_on_start", true);

  if (db.has_parent_path()) fs::create_directories(db.parent_path());
  ProfileStore store(db);
  std::optional<RoadNetwork> network;
  if (!roads_file.empty()) {
    try {
      network = load_road_network(roads_file);
    } catch (const std::exception& e) {
      throw services::ServiceConfigError(ctx.config_path.string() + ": profile_store.roads: " + e.what());
    }
  }
  const auto c0 = store.counts();
  spdlog::info("{}: store {} (schema v{}): {} sections, {} revisions, {} vehicles; roads: {}", service_id,
               db.string(), store.schema_version(), c0.sections, c0.section_revisions, c0.vehicles,
               network ? roads_file.string() : std::string("none (bbox only from stored boxes)"));
  // Boxes of stored sections that have none yet (roads given after they were stored).
  if (network)
    for (const auto& r : store.sections())
      if (!r.bbox)
        if (auto b = profile_store::section_bbox(*network, r.section_id)) store.set_section_bbox(r.section_id, *b);

  transport::Participant participant(ctx.dds);
  transport::Publisher<fleet::SectionProfile> profiles_out(participant, transport::topics::kSectionProfiles);
  transport::Publisher<fleet::VehicleCalibration> calibrations_out(participant, transport::topics::kVehicleCalibrations);
  transport::Publisher<fleet::QueryReply> replies_out(participant, transport::topics::kQueryReplies);
  services::HealthPublisher health(participant, service_id, "profile-store", ctx.health_period);
  auto update_counts = [&] {
    const auto c = store.counts();
    health.set("profiles_stored", static_cast<double>(c.sections));
    health.set("revisions", static_cast<double>(c.section_revisions));
    health.set("vehicles_stored", static_cast<double>(c.vehicles));
    health.set("calibration_revisions", static_cast<double>(c.calibration_revisions));
  };
  update_counts();
  for (const char* k : {"queries_answered", "bad_queries", "errors", "samples_ignored", "republished"}) health.set(k, 0);

  if (republish_on_start) {
    std::size_t n = 0;
    for (const auto& r : store.sections()) n += profiles_out.write(services::to_dds(r)) ? 1 : 0;
    for (const auto& c : store.calibrations()) n += calibrations_out.write(services::to_dds(c)) ? 1 : 0;
    health.add("republished", static_cast<double>(n));
    spdlog::info("{}: republished {} stored samples", service_id, n);
  }

  WorkQueue queue;
  transport::Subscriber<fleet::SectionProfile> profiles_in(participant, transport::topics::kSectionProfiles,
                                                           [&](const fleet::SectionProfile& s) { queue.push(s); });
  transport::Subscriber<fleet::VehicleCalibration> calibrations_in(
      participant, transport::topics::kVehicleCalibrations, [&](const fleet::VehicleCalibration& c) { queue.push(c); });
  transport::Subscriber<fleet::Query> queries_in(participant, transport::topics::kQueries,
                                                 [&](const fleet::Query& q) { queue.push(q); });
  health.set_state("running");
  spdlog::info("{}: running on DDS domain {} ({})", service_id, ctx.dds.domain_id, ctx.dds.participant_profile);

  auto handle = [&](Item& item) {
    if (auto* s = std::get_if<fleet::SectionProfile>(&item)) {
      if (const auto err = services::validate(*s); !err.empty()) {
        spdlog::warn("{}: section profile '{}' rejected: {}", service_id, s->section_id(), err);
        health.add("errors");
        return;
      }
      auto rec = services::to_record(*s);
      if (network) rec.bbox = profile_store::section_bbox(*network, rec.section_id);
      if (!store.put_section(rec)) {
        health.add("samples_ignored");  // revision <= stored (redelivery, our own republication)
        return;
      }
      spdlog::debug("{}: stored {} revision {}", service_id, rec.section_id, rec.revision);
      update_counts();
      if (!profiles_out.write(*s)) {
        spdlog::error("{}: republishing {} failed", service_id, rec.section_id);
        health.add("errors");
      }
    } else if (auto* c = std::get_if<fleet::VehicleCalibration>(&item)) {
      if (const auto err = services::validate(*c); !err.empty()) {
        spdlog::warn("{}: calibration of '{}' rejected: {}", service_id, c->vehicle_id(), err);
        health.add("errors");
        return;
      }
      if (!store.put_calibration(services::to_record(*c))) {
        health.add("samples_ignored");
        return;
      }
      update_counts();
      if (!calibrations_out.write(*c)) health.add("errors");
    } else if (auto* q = std::get_if<fleet::Query>(&item)) {
      auto reply = profile_store::answer_query(store, *q);
      if (!reply) return;
      spdlog::debug("{}: query {} '{}' from {}: status {}, {} profiles, {} calibrations", service_id,
                    q->correlation_id(), q->kind(), q->client_id(), reply->status(), reply->profiles().size(),
                    reply->calibrations().size());
      if (reply->status() == profile_store::kBadRequest) health.add("bad_queries");
      if (reply->status() == profile_store::kInternalError) health.add("errors");
      if (!replies_out.write(*reply)) {
        spdlog::error("{}: reply to {} failed", service_id, q->correlation_id());
        health.add("errors");
      }
      health.add("queries_answered");
    }
  };

  while (!shutdown.requested()) {
    auto item = queue.pop(200ms);
    if (!item) continue;
    try {
      handle(*item);
    } catch (const std::exception& e) {  // a store failure must not stop the service
      spdlog::error("{}: {}", service_id, e.what());
      health.add("errors");
    }
  }
  spdlog::info("{}: shutting down (signal {})", service_id, shutdown.signal_number());
  health.set_state("stopping");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"profile-store - persists roadfleet section profiles and calibrations, answers queries"};
  Options opt;
  app.add_option("--config", opt.config, "service YAML (config/services/profile-store.yaml)")->required();
  app.add_option("--dds", opt.dds, "DDS config YAML (overrides the service YAML's dds_config)");
  app.add_option("--db", opt.db, "SQLite file (overrides profile_store.db_path)");
  app.add_option("--roads", opt.roads, "road network GeoJSON (overrides profile_store.roads)");
  app.add_option("--log-level", opt.log_level, "trace, debug, info, warn, error (overrides log_level)");
  CLI11_PARSE(app, argc, argv);
  try {
    return run(opt);
  } catch (const std::exception& e) {
    std::cerr << "profile-store: " << e.what() << "\n";
    return 1;
  }
}
