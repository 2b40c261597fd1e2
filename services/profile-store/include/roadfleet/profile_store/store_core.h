#pragma once
// The profile store's work without DDS (src/main.cpp wires it): section profiles and
// calibrations from DDS are validated (services/common store_records.h), stored in the
// ProfileStore when newer than the stored revision, and then republished (the service's
// writers are transient-local, keep-last 1: late joiners get every section at once);
// queries are answered (query_handler.h) when they are the store's.
//
// Samples arrive on listener threads (push: cheap, any thread) and are handled one at a
// time by the thread calling process_next, so that SQLite and the writers are used from
// one thread. A failure on one sample (store error, failed write) is logged and counted
// in `errors`; it never stops the service. A sample the file cannot take (disk full,
// read-only, I/O error) is kept in memory, latest per section/vehicle, and tried again
// every `retry_period` until it is stored: `degraded()` is true meanwhile (fleet/health
// "degraded", counters storage_errors and unstored), so nothing is lost silently.
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "roadfleet.h"
#include "roadfleet/geo/road_network.h"
#include "roadfleet/store/profile_store.h"

namespace roadfleet::profile_store {

/// Where results go (DDS writers in the service, vectors in tests); each returns false
/// when the write failed. Called from the thread that calls process_next/republish.
struct StoreOutputs {
  std::function<bool(const fleet::SectionProfile&)> profile;
  std::function<bool(const fleet::VehicleCalibration&)> calibration;
  std::function<bool(const fleet::QueryReply&)> reply;
};

/// What the store accepts from the network (profile_store config keys of the same names,
/// README "Hostile input and load"): samples beyond them are rejected with a log line
/// and counted (samples_rejected), replies beyond max_reply_bytes get status bad request.
struct StoreLimits {
  std::size_t max_profile_samples = 200'000;  ///< elevations_m per section (a 100 m section at 0.05 m: 2 000)
  std::size_t max_vehicle_ids = 10'000;       ///< vehicle_ids per section
  std::size_t max_parameters = 64;            ///< parameters per calibration
  std::size_t max_id_bytes = 256;             ///< section_id, road_id, vehicle_id, model, names
  std::size_t max_reply_bytes = 64u << 20;    ///< query_handler.h kDefaultMaxReplyBytes
  std::size_t max_queued = 10'000;            ///< samples waiting for process_next; the listener waits beyond
};

/// Why a sample breaks `limits` (or names a section not in `network`, when given); empty if fine.
std::string check_limits(const fleet::SectionProfile& sample, const StoreLimits& limits, const RoadNetwork* network);
std::string check_limits(const fleet::VehicleCalibration& sample, const StoreLimits& limits);

struct StoreCounters {
  StoreCounts stored;                ///< what the file holds (after the last stored sample)
  std::size_t queries_answered = 0;  ///< replies sent (any status)
  std::size_t bad_queries = 0;       ///< replies with QueryStatus::kBadRequest
  std::size_t errors = 0;            ///< invalid samples, store failures, failed writes
  std::size_t samples_ignored = 0;   ///< revision not newer than the stored one (redelivery, own republication)
  std::size_t republished = 0;       ///< samples written by republish()
  std::size_t samples_rejected = 0;  ///< invalid or beyond StoreLimits (also counted in errors)
  std::size_t storage_errors = 0;    ///< writes the store file refused (each try)
  std::size_t unstored = 0;          ///< samples kept in memory until the file takes them
  /// fleet/health counters: profiles_stored, revisions, vehicles_stored,
  /// calibration_revisions, queries_answered, bad_queries, errors, samples_ignored, republished,
  /// storage_errors, unstored, samples_rejected.
  std::vector<std::pair<std::string, double>> health_counters() const;
};

class StoreCore {
 public:
  /// `network` (optional) gives stored sections their bounding boxes (bbox queries).
  StoreCore(ProfileStore& store, std::optional<RoadNetwork> network, std::string service_id, StoreOutputs outputs,
            StoreLimits limits = {});

  /// Boxes for stored sections that have none yet (roads given after they were stored).
  void fill_missing_bboxes();
  /// Writes every stored section's and vehicle's latest revision; returns how many.
  std::size_t republish();

  void push(fleet::SectionProfile sample);
  void push(fleet::VehicleCalibration sample);
  void push(fleet::Query query);
  /// Handles the oldest queued sample, waiting up to `timeout` for one; false if none came.
  bool process_next(std::chrono::milliseconds timeout);

  StoreCounters counters() const;
  /// True while samples wait in memory because the file refused them.
  bool degraded() const;
  std::chrono::milliseconds retry_period{2000};

 private:
  using Item = std::variant<fleet::SectionProfile, fleet::VehicleCalibration, fleet::Query>;
  void enqueue(Item item);
  void handle(const fleet::SectionProfile& sample);
  void handle(const fleet::VehicleCalibration& sample);
  void handle(const fleet::Query& query);
  void count(std::size_t StoreCounters::*counter, std::size_t n = 1);
  /// Stores a sample with `put` (true: stored, false: not newer); on a storage error keeps
  /// `item` under `key` for a retry and returns nullopt.
  std::optional<bool> store_or_keep(const std::string& key, const Item& item, const std::function<bool()>& put);
  void retry_unstored();

  ProfileStore& store_;
  std::optional<RoadNetwork> network_;
  std::string service_id_;
  StoreOutputs out_;
  StoreLimits limits_;

  std::mutex queue_mu_;
  std::condition_variable queue_cv_;
  std::deque<Item> queue_;
  std::map<std::string, Item> unstored_;  // "s:<section>" / "c:<vehicle>" -> latest refused sample (processing thread)
  std::chrono::steady_clock::time_point next_retry_{};

  mutable std::mutex counters_mu_;
  StoreCounters counters_;
};

}  // namespace roadfleet::profile_store
