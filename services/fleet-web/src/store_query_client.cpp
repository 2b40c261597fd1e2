#include "roadfleet/fleet_web/store_query_client.h"

#include <spdlog/spdlog.h>

#include <stdexcept>

#include "roadfleet/services/query_protocol.h"
#include "roadfleet/services/store_records.h"

namespace roadfleet::fleet_web {
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

StoreQueryClient::StoreQueryClient(const transport::Participant& participant, std::string client_id,
                                   std::chrono::milliseconds timeout)
    : client_id_(std::move(client_id)),
      timeout_(timeout),
      replies_in_(participant, transport::topics::kQueryReplies,
                  [this](const fleet::QueryReply& r) {
                    if (r.client_id() != client_id_) return;
                    std::lock_guard lk(mu_);
                    if (replies_.size() > 64) replies_.clear();  // late replies nobody waits for
                    replies_.emplace(r.correlation_id(), r);
                    cv_.notify_all();
                  }),
      queries_out_(participant, transport::topics::kQueries) {}

std::vector<SectionProfileRecord> StoreQueryClient::history(const std::string& section_id) {
  const auto deadline = Clock::now() + timeout_;
  if (!queries_out_.wait_for_matched(1, timeout_))
    throw std::runtime_error("no profile store on fleet/queries within " + std::to_string(timeout_.count()) + " ms");
  const std::string correlation_id = client_id_ + "-" + std::to_string(++counter_);
  const fleet::Query q = services::make_query(client_id_, correlation_id, services::query_kind::kHistory,
                                              {{std::string(services::query_arg::kSectionId), section_id}});
  std::chrono::milliseconds wait = 150ms;
  std::unique_lock lk(mu_);
  while (Clock::now() < deadline) {
    lk.unlock();
    if (!queries_out_.write(q)) spdlog::warn("fleet-web: history query write failed");
    lk.lock();
    const auto until = std::min(deadline, Clock::now() + wait);
    wait = std::min<std::chrono::milliseconds>(2 * wait, 1000ms);
    if (cv_.wait_until(lk, until, [&] { return replies_.count(correlation_id) > 0; })) {
      const fleet::QueryReply reply = replies_.at(correlation_id);
      replies_.erase(correlation_id);
      lk.unlock();
      const auto status = services::status_of(reply);
      if (status == services::QueryStatus::kNotFound) return {};
      if (status != services::QueryStatus::kOk)
        throw std::runtime_error("profile store: " + std::string(services::to_string(status)) + ": " + reply.error());
      std::vector<SectionProfileRecord> v;
      for (const auto& p : reply.profiles()) v.push_back(services::to_record(p));
      return v;
    }
  }
  // A reply that arrives later is dropped by the next query's wait (its id differs).
  throw std::runtime_error("no reply from the profile store to 'history' within " + std::to_string(timeout_.count()) +
                           " ms");
}

}  // namespace roadfleet::fleet_web
