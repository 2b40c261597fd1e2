#pragma once
// One ack per pass when several fleet-solvers store every pass (docs/decisions.md D26).
// Every solver makes the ack of every pass it stores; the gate writes it only when the
// pass is this solver's (SectionShare::owns_pass) and holds it otherwise, until the ack of
// the pass's owner is seen on fleet/pass_acks (then dropped) or the members change and the
// pass became ours (then written). So a pass whose owner dies before acking is acked by
// the solver that takes over its share, and agents never see two solvers' acks for it
// while the members stay the same. Until release() (the start-up's revision_sync_s, while
// the other solvers are discovered) every ack is held. An ack this solver wrote less than
// `repeat_after` ago is not written again: agents resend every unacked pass when a new
// reader of fleet/passes matches (so that a solver that joins gets it), and the repeat of an
// ack still on its way is no news to the agent; an agent that lost it resends later
// (resend_interval_s) and is acked then. DDS-free; thread-safe.
#include <chrono>
#include <cstddef>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "roadfleet.h"
#include "roadfleet/fleet_solver/section_share.h"

namespace roadfleet::services {

class AckGate {
 public:
  using Write = std::function<void(const fleet::PassAck&)>;
  /// Remembers up to `remember` pass ids acked by others and holds up to `max_held` acks
  /// (the oldest dropped beyond: its agent resends the pass and it is acked then).
  AckGate(const SectionShare& share, Write write, std::chrono::milliseconds repeat_after = std::chrono::seconds(5),
          std::size_t remember = 100000, std::size_t max_held = 100000);

  /// An ack this solver made (SolverOutputs::ack): written now when the pass is ours.
  void offer(const fleet::PassAck& ack);
  /// An ack seen on fleet/pass_acks from another solver.
  void seen(const std::string& pass_id);
  /// From now on acks may be written; writes the held ones that are ours.
  void release();
  /// The members changed (SectionShare already updated): writes the held acks now ours.
  void members_changed();

  std::size_t held() const;
  std::size_t written() const;
  std::size_t repeats_suppressed() const;

 private:
  void flush_owned();  // called with mu_ unlocked

  const SectionShare& share_;
  Write write_;
  const std::chrono::milliseconds repeat_after_;
  const std::size_t remember_, max_held_;
  mutable std::mutex mu_;
  bool released_ = false;
  std::map<std::string, fleet::PassAck> held_;
  std::deque<std::string> held_order_;
  std::set<std::string> seen_;
  std::deque<std::string> seen_order_;
  std::map<std::string, std::chrono::steady_clock::time_point> written_at_;  // our last write of a pass's ack
  std::deque<std::string> written_order_;
  std::size_t written_ = 0, repeats_suppressed_ = 0;
  void note_written_locked(const std::string& pass_id);
};

}  // namespace roadfleet::services
