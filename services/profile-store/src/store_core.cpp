#include "roadfleet/profile_store/store_core.h"

#include <spdlog/spdlog.h>

#include "roadfleet/profile_store/query_handler.h"
#include "roadfleet/services/store_records.h"

namespace roadfleet::profile_store {
namespace {
template <typename Variant>
std::uint32_t revision_of(const Variant& item) {
  return std::visit(
      [](const auto& v) -> std::uint32_t {
        if constexpr (requires { v.revision(); }) return v.revision();
        else return 0u;
      },
      item);
}
}  // namespace

std::vector<std::pair<std::string, double>> StoreCounters::health_counters() const {
  const auto d = [](std::size_t n) { return static_cast<double>(n); };
  return {{"profiles_stored", d(stored.sections)},
          {"revisions", d(stored.section_revisions)},
          {"vehicles_stored", d(stored.vehicles)},
          {"calibration_revisions", d(stored.calibration_revisions)},
          {"queries_answered", d(queries_answered)},
          {"bad_queries", d(bad_queries)},
          {"errors", d(errors)},
          {"samples_ignored", d(samples_ignored)},
          {"republished", d(republished)},
          {"storage_errors", d(storage_errors)},
          {"unstored", d(unstored)},
          {"samples_rejected", d(samples_rejected)}};
}

namespace {
std::string too_many(const char* field, std::size_t n, std::size_t max, const char* key) {
  return std::string(field) + ": " + std::to_string(n) + ", at most " + std::to_string(max) + " (profile_store." + key +
         ")";
}
}  // namespace

std::string check_limits(const fleet::SectionProfile& s, const StoreLimits& lim, const RoadNetwork* network) {
  for (const auto& [field, text] : {std::pair<const char*, const std::string*>{"section_id", &s.section_id()},
                                    {"road_id", &s.road_id()}, {"iso8608_class", &s.iso8608_class()}})
    if (text->size() > lim.max_id_bytes) return too_many(field, text->size(), lim.max_id_bytes, "max_id_bytes");
  if (s.elevations_m().size() > lim.max_profile_samples)
    return too_many("elevations_m", s.elevations_m().size(), lim.max_profile_samples, "max_profile_samples");
  if (s.pass_spread_m().size() > lim.max_profile_samples)
    return too_many("pass_spread_m", s.pass_spread_m().size(), lim.max_profile_samples, "max_profile_samples");
  if (s.vehicle_ids().size() > lim.max_vehicle_ids)
    return too_many("vehicle_ids", s.vehicle_ids().size(), lim.max_vehicle_ids, "max_vehicle_ids");
  for (const auto& v : s.vehicle_ids())
    if (v.size() > lim.max_id_bytes) return too_many("vehicle_ids[]", v.size(), lim.max_id_bytes, "max_id_bytes");
  if (network && !network->find_section(s.section_id()))
    return "section_id '" + s.section_id() + "': not a section of the road network (profile_store.roads)";
  return {};
}

std::string check_limits(const fleet::VehicleCalibration& c, const StoreLimits& lim) {
  for (const auto& [field, text] : {std::pair<const char*, const std::string*>{"vehicle_id", &c.vehicle_id()},
                                    {"model", &c.model()}})
    if (text->size() > lim.max_id_bytes) return too_many(field, text->size(), lim.max_id_bytes, "max_id_bytes");
  if (c.parameters().size() > lim.max_parameters)
    return too_many("parameters", c.parameters().size(), lim.max_parameters, "max_parameters");
  if (c.parameter_names().size() > lim.max_parameters)
    return too_many("parameter_names", c.parameter_names().size(), lim.max_parameters, "max_parameters");
  for (const auto& n : c.parameter_names())
    if (n.size() > lim.max_id_bytes) return too_many("parameter_names[]", n.size(), lim.max_id_bytes, "max_id_bytes");
  return {};
}

StoreCore::StoreCore(ProfileStore& store, std::optional<RoadNetwork> network, std::string service_id,
                     StoreOutputs outputs, StoreLimits limits)
    : store_(store),
      network_(std::move(network)),
      service_id_(std::move(service_id)),
      out_(std::move(outputs)),
      limits_(limits) {
  counters_.stored = store_.counts();
}

void StoreCore::fill_missing_bboxes() {
  if (!network_) return;
  for (const auto& r : store_.sections())
    if (!r.bbox)
      if (auto b = section_bbox(*network_, r.section_id)) store_.set_section_bbox(r.section_id, *b);
}

std::size_t StoreCore::republish() {
  std::size_t n = 0;
  for (const auto& r : store_.sections()) n += out_.profile(services::to_dds(r)) ? 1 : 0;
  for (const auto& c : store_.calibrations()) n += out_.calibration(services::to_dds(c)) ? 1 : 0;
  count(&StoreCounters::republished, n);
  return n;
}

void StoreCore::push(fleet::SectionProfile sample) { enqueue(std::move(sample)); }
void StoreCore::push(fleet::VehicleCalibration sample) { enqueue(std::move(sample)); }
void StoreCore::push(fleet::Query query) { enqueue(std::move(query)); }

void StoreCore::enqueue(Item item) {
  {
    // Bounded: the listener waits (reliable flow control holds the writers) rather than
    // the queue growing without limit under a flood.
    std::unique_lock lk(queue_mu_);
    queue_cv_.wait(lk, [&] { return queue_.size() < limits_.max_queued; });
    queue_.push_back(std::move(item));
  }
  queue_cv_.notify_all();
}

bool StoreCore::process_next(std::chrono::milliseconds timeout) {
  if (!unstored_.empty() && std::chrono::steady_clock::now() >= next_retry_) {
    retry_unstored();
    next_retry_ = std::chrono::steady_clock::now() + retry_period;
  }
  std::optional<Item> item;
  {
    std::unique_lock lk(queue_mu_);
    if (!queue_cv_.wait_for(lk, timeout, [&] { return !queue_.empty(); })) return false;
    item = std::move(queue_.front());
    queue_.pop_front();
  }
  queue_cv_.notify_all();  // a listener may wait for room
  try {
    std::visit([this](const auto& sample) { handle(sample); }, *item);
  } catch (const std::exception& e) {  // a store failure must not stop the service
    spdlog::error("{}: {}", service_id_, e.what());
    count(&StoreCounters::errors);
  }
  return true;
}

void StoreCore::handle(const fleet::SectionProfile& s) {
  std::string err = check_limits(s, limits_, network_ ? &*network_ : nullptr);
  if (err.empty()) err = services::validate(s);
  if (!err.empty()) {
    spdlog::warn("{}: section profile '{}' rejected: {}", service_id_, s.section_id().substr(0, 256), err);
    count(&StoreCounters::errors);
    count(&StoreCounters::samples_rejected);
    return;
  }
  auto rec = services::to_record(s);
  if (network_) rec.bbox = section_bbox(*network_, rec.section_id);
  const auto put = store_or_keep("s:" + rec.section_id, s, [&] { return store_.put_section(rec); });
  if (!put) return;  // kept for a retry
  if (!*put) {
    count(&StoreCounters::samples_ignored);  // revision <= stored (redelivery, our own republication)
    return;
  }
  spdlog::debug("{}: stored {} revision {}", service_id_, rec.section_id, rec.revision);
  const StoreCounts stored = store_.counts();
  {
    std::lock_guard lk(counters_mu_);
    counters_.stored = stored;
  }
  if (!out_.profile(s)) {
    spdlog::error("{}: republishing {} failed", service_id_, rec.section_id);
    count(&StoreCounters::errors);
  }
}

void StoreCore::handle(const fleet::VehicleCalibration& c) {
  std::string err = check_limits(c, limits_);
  if (err.empty()) err = services::validate(c);
  if (!err.empty()) {
    spdlog::warn("{}: calibration of '{}' rejected: {}", service_id_, c.vehicle_id().substr(0, 256), err);
    count(&StoreCounters::errors);
    count(&StoreCounters::samples_rejected);
    return;
  }
  const auto put =
      store_or_keep("c:" + c.vehicle_id(), c, [&] { return store_.put_calibration(services::to_record(c)); });
  if (!put) return;  // kept for a retry
  if (!*put) {
    count(&StoreCounters::samples_ignored);
    return;
  }
  const StoreCounts stored = store_.counts();
  {
    std::lock_guard lk(counters_mu_);
    counters_.stored = stored;
  }
  if (!out_.calibration(c)) count(&StoreCounters::errors);
}

void StoreCore::handle(const fleet::Query& q) {
  auto reply = answer_query(store_, q, limits_.max_reply_bytes);
  if (!reply) return;  // another service's kind
  const QueryStatus status = services::status_of(*reply);
  spdlog::debug("{}: query {} '{}' from {}: status {}, {} profiles, {} calibrations", service_id_,
                q.correlation_id().substr(0, 256), q.kind().substr(0, 64), q.client_id().substr(0, 256),
                services::to_string(status), reply->profiles().size(), reply->calibrations().size());
  if (status == QueryStatus::kBadRequest) {
    spdlog::warn("{}: query {} '{}' from {}: bad request: {}", service_id_, q.correlation_id().substr(0, 256),
                 q.kind().substr(0, 64), q.client_id().substr(0, 256), reply->error());
    count(&StoreCounters::bad_queries);
  }
  if (status == QueryStatus::kInternalError) count(&StoreCounters::errors);
  if (!out_.reply(*reply)) {
    spdlog::error("{}: reply to {} failed", service_id_, q.correlation_id());
    count(&StoreCounters::errors);
  }
  count(&StoreCounters::queries_answered);
}

std::optional<bool> StoreCore::store_or_keep(const std::string& key, const Item& item,
                                             const std::function<bool()>& put) {
  bool stored = false;
  try {
    stored = put();
  } catch (const sqlite::Error& e) {  // the file refused it: keep the latest for a retry
    auto it = unstored_.find(key);
    if (it == unstored_.end() || revision_of(it->second) <= revision_of(item)) unstored_[key] = item;
    spdlog::error("{}: not stored, kept in memory and tried again every {} ms: {}", service_id_, retry_period.count(),
                  e.what());
    std::lock_guard lk(counters_mu_);
    ++counters_.storage_errors;
    counters_.unstored = unstored_.size();
    return std::nullopt;
  }
  if (auto it = unstored_.find(key); it != unstored_.end() && revision_of(it->second) <= revision_of(item))
    unstored_.erase(it);
  std::lock_guard lk(counters_mu_);
  counters_.unstored = unstored_.size();
  return stored;
}

void StoreCore::retry_unstored() {
  auto pending = unstored_;
  spdlog::info("{}: trying {} unstored samples again", service_id_, pending.size());
  for (const auto& [key, item] : pending) {
    try {
      std::visit([this](const auto& sample) { handle(sample); }, item);
    } catch (const std::exception& e) {
      spdlog::error("{}: {}", service_id_, e.what());
    }
  }
}

bool StoreCore::degraded() const {
  std::lock_guard lk(counters_mu_);
  return counters_.unstored > 0;
}

void StoreCore::count(std::size_t StoreCounters::*counter, std::size_t n) {
  std::lock_guard lk(counters_mu_);
  counters_.*counter += n;
}

StoreCounters StoreCore::counters() const {
  std::lock_guard lk(counters_mu_);
  return counters_;
}

}  // namespace roadfleet::profile_store
