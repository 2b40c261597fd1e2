#pragma once
// Asks the profile store over fleet/queries -> fleet/query_replies (services/common
// query_protocol.h), as `fleetctl show --history` does: the history of a section. The
// query is resent with back-off until a reply with its correlation id arrives or the
// timeout passes (the store may match the reply reader a moment after the query writer).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "roadfleet.h"
#include "roadfleet/store/profile_store.h"
#include "roadfleet/transport/endpoint.h"

namespace roadfleet::fleet_web {

class StoreQueryClient {
 public:
  StoreQueryClient(const transport::Participant& participant, std::string client_id,
                   std::chrono::milliseconds timeout);

  /// Every stored revision of the section, oldest first; empty if the store does not
  /// know it. Throws std::runtime_error on timeout or an error reply (status and text).
  std::vector<SectionProfileRecord> history(const std::string& section_id);

 private:
  std::string client_id_;
  std::chrono::milliseconds timeout_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::map<std::string, fleet::QueryReply> replies_;
  std::atomic<std::uint64_t> counter_{0};
  transport::Subscriber<fleet::QueryReply> replies_in_;
  transport::Publisher<fleet::Query> queries_out_;
};

}  // namespace roadfleet::fleet_web
