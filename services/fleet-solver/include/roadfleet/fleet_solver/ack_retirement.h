#pragma once
// Which fleet/pass_acks instances to unregister (DDS-free; the service's main does the
// unregistering). The topic is keyed by pass_id with a bounded number of instances
// (config/dds/qos_profiles.xml, rf_pass_acks_*: 10 000), and every ack registers one: a
// solver that never unregistered them stopped acking after 10 000 passes. An ack's
// instance is unregistered `linger` after its last write: long enough for a reliable
// reader to have it (heartbeats every few 100 ms on loopback), and if one did not, the
// agent resends the pass after resend_interval_s and is acked again (nothing is lost).
// Unregistering earlier would replace the ack in the keep-last-1 history before it was
// delivered. Holds one entry per ack written in the last `linger`.
#include <chrono>
#include <cstddef>
#include <deque>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace roadfleet::services {

class AckRetirement {
 public:
  using Clock = std::chrono::steady_clock;
  explicit AckRetirement(Clock::duration linger) : linger_(linger) {}

  /// An ack of `pass_id` was written at `now` (again: its retirement moves to now + linger).
  void written(const std::string& pass_id, Clock::time_point now) {
    last_[pass_id] = now;
    queue_.emplace_back(now, pass_id);
  }
  /// The pass ids whose last ack was written at least `linger` before `now`, oldest first;
  /// they are forgotten (a later write starts over).
  std::vector<std::string> due(Clock::time_point now) {
    std::vector<std::string> out;
    while (!queue_.empty() && queue_.front().first + linger_ <= now) {
      auto [t, id] = std::move(queue_.front());
      queue_.pop_front();
      if (auto it = last_.find(id); it != last_.end() && it->second == t) {
        last_.erase(it);
        out.push_back(std::move(id));
      }
    }
    return out;
  }
  /// Instances registered and not yet due.
  std::size_t pending() const { return last_.size(); }

 private:
  Clock::duration linger_;
  std::deque<std::pair<Clock::time_point, std::string>> queue_;
  std::map<std::string, Clock::time_point> last_;
};

}  // namespace roadfleet::services
