#pragma once
// The vehicle agent's delivery logic without DDS (src/main.cpp wires it): every pass of
// the source goes into the spool (pass_spool.h) and is published until the solver's
// verdict on fleet/pass_acks arrives.
//
// step(now, matched_readers), called periodically from one thread:
//  1. verdicts queued by on_ack are recorded in the spool (an acked pass is not sent
//     again, also after a restart);
//  2. source passes are released into the spool, all at once, or with `realtime` each
//     one only after the previous one's duration (samples x sample interval) has elapsed.
//     Spool limit (`spool_limit_bytes` of unacked pass data, 0: none): a pass that would
//     exceed it stays in the source, in order, until acks make room; nothing is dropped.
//     While that is so, health counter spool_full is 1 (spool_full_events counts each
//     time the limit was reached);
//  3. with at least one reader of fleet/passes matched, every unacked pass is sent (as
//     chunks of at most max_chunk_samples) unless it was sent since the last new reader
//     matched and less than resend_interval_s ago. A new reader (matched count rising,
//     e.g. a solver restart) makes every unacked pass due at once. A failed write stops
//     the round; the pass is tried again in the next step.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "roadfleet.h"
#include "roadfleet/passfile/pass.h"
#include "roadfleet/vehicle_agent/pass_spool.h"

namespace roadfleet::services {

struct AgentSettings {
  std::string agent_id = "vehicle-agent";  ///< source id of published chunks
  std::string vehicle_id;                  ///< acks of other vehicles are ignored; empty: every vehicle's
  std::size_t max_chunk_samples = 60000;   ///< > 0
  double resend_interval_s = 30.0;
  bool realtime = false;
  std::uint64_t spool_limit_bytes = 0;     ///< unacked pass data kept at most (0: no limit)
};

struct AgentStatus {
  std::size_t pending = 0;                        ///< passes in the spool without a verdict
  std::size_t accepted_total = 0, rejected_total = 0;  ///< verdicts in the spool, ever
  std::size_t source_remaining = 0;               ///< source passes not yet in the spool
  std::uint64_t spool_bytes = 0;                  ///< unacked pass data in the spool
  bool spool_full = false;                        ///< a source pass waits for room in the spool
  double spool_full_events = 0;                   ///< times the limit was reached, since start
  double published = 0, acked = 0, rejected = 0;  ///< passes sent (incl. resends) and verdicts, since start
  /// Source exhausted and every pass has its verdict.
  bool done() const { return source_remaining == 0 && pending == 0; }
  /// fleet/health counters: spooled, published, acked, rejected, source_remaining,
  /// spool_bytes, spool_full, spool_full_events.
  std::vector<std::pair<std::string, double>> health_counters() const;
};

class AgentCore {
 public:
  using Clock = std::chrono::steady_clock;
  /// Publishes one chunk on fleet/passes; false when the write failed.
  using ChunkWriter = std::function<bool(const fleet::Pass&)>;

  AgentCore(PassSpool& spool, std::vector<Pass> source, AgentSettings settings, ChunkWriter write);

  /// A verdict from fleet/pass_acks (any thread; cheap).
  void on_ack(const fleet::PassAck& ack);
  /// One round at `now` with `matched_readers` readers of fleet/passes matched (see the
  /// header comment). `stop`, if set, is asked between passes and ends the round early.
  AgentStatus step(Clock::time_point now, std::size_t matched_readers, const std::function<bool()>& stop = {});

 private:
  PassSpool& spool_;
  std::vector<Pass> source_;
  AgentSettings settings_;
  ChunkWriter write_;
  std::mutex ack_mu_;
  std::deque<fleet::PassAck> acks_;  // from on_ack, taken by step
  std::size_t next_source_ = 0;
  Clock::time_point next_release_ = Clock::time_point::min();
  std::size_t last_matched_ = 0;
  std::uint64_t epoch_ = 0;  // +1 each time a new reader matches
  std::map<std::string, std::pair<std::uint64_t, Clock::time_point>> sent_;  // pass -> (epoch, when)
  double published_ = 0, acked_ = 0, rejected_ = 0;
  bool spool_full_ = false;
  double spool_full_events_ = 0;
};

}  // namespace roadfleet::services
