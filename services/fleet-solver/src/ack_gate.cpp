#include "roadfleet/fleet_solver/ack_gate.h"

#include <spdlog/spdlog.h>

namespace roadfleet::services {

AckGate::AckGate(const SectionShare& share, Write write, std::chrono::milliseconds repeat_after, std::size_t remember,
                 std::size_t max_held)
    : share_(share), write_(std::move(write)), repeat_after_(repeat_after), remember_(remember), max_held_(max_held) {}

void AckGate::note_written_locked(const std::string& pass_id) {
  ++written_;
  if (written_at_.insert_or_assign(pass_id, std::chrono::steady_clock::now()).second) {
    written_order_.push_back(pass_id);
    while (written_order_.size() > remember_) {
      written_at_.erase(written_order_.front());
      written_order_.pop_front();
    }
  }
}

void AckGate::offer(const fleet::PassAck& ack) {
  {
    std::lock_guard lk(mu_);
    if (seen_.count(ack.pass_id())) return;  // its owner acked it already
    if (!released_ || !share_.owns_pass(ack.pass_id())) {
      if (held_.insert_or_assign(ack.pass_id(), ack).second) held_order_.push_back(ack.pass_id());
      if (held_order_.size() > 2 * held_.size() + 1024) {  // ids acked meanwhile: drop them from the order
        std::deque<std::string> order;
        for (auto& id : held_order_)
          if (held_.count(id)) order.push_back(std::move(id));
        held_order_ = std::move(order);
      }
      while (held_.size() > max_held_ && !held_order_.empty()) {
        spdlog::warn("ack of {} dropped from the held acks (more than {}); the agent resends it", held_order_.front(),
                     max_held_);
        held_.erase(held_order_.front());
        held_order_.pop_front();
      }
      return;
    }
    if (const auto it = written_at_.find(ack.pass_id());
        it != written_at_.end() && std::chrono::steady_clock::now() - it->second < repeat_after_) {
      ++repeats_suppressed_;  // a resend of a pass whose ack is on its way
      return;
    }
    note_written_locked(ack.pass_id());
  }
  write_(ack);
}

void AckGate::seen(const std::string& pass_id) {
  std::lock_guard lk(mu_);
  if (seen_.insert(pass_id).second) {
    seen_order_.push_back(pass_id);
    while (seen_order_.size() > remember_) {
      seen_.erase(seen_order_.front());
      seen_order_.pop_front();
    }
  }
  held_.erase(pass_id);  // its id stays in held_order_ until trimmed: harmless
}

void AckGate::release() {
  {
    std::lock_guard lk(mu_);
    released_ = true;
  }
  flush_owned();
}

void AckGate::members_changed() { flush_owned(); }

void AckGate::flush_owned() {
  std::vector<fleet::PassAck> out;
  {
    std::lock_guard lk(mu_);
    if (!released_) return;
    for (auto it = held_.begin(); it != held_.end();) {
      if (share_.owns_pass(it->first)) {
        out.push_back(std::move(it->second));
        it = held_.erase(it);
      } else {
        ++it;
      }
    }
    if (held_.empty()) held_order_.clear();
    for (const auto& a : out) note_written_locked(a.pass_id());
  }
  for (const auto& a : out) write_(a);
}

std::size_t AckGate::held() const {
  std::lock_guard lk(mu_);
  return held_.size();
}

std::size_t AckGate::repeats_suppressed() const {
  std::lock_guard lk(mu_);
  return repeats_suppressed_;
}

std::size_t AckGate::written() const {
  std::lock_guard lk(mu_);
  return written_;
}

}  // namespace roadfleet::services
