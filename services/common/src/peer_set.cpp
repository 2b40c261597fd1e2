#include "roadfleet/services/peer_set.h"

#include <spdlog/spdlog.h>

#include <algorithm>

namespace roadfleet::services {

PeerSet::PeerSet(std::string kind, std::string self_id, Changed on_change)
    : kind_(std::move(kind)), self_(std::move(self_id)), on_change_(std::move(on_change)) {}

std::vector<std::string> PeerSet::members_locked() const {
  std::set<std::string> m{self_};
  for (const auto& [writer, service] : service_of_)
    if (alive_.count(writer)) m.insert(service);
  return {m.begin(), m.end()};
}

std::vector<std::string> PeerSet::members() const {
  std::lock_guard lk(mu_);
  return members_locked();
}

void PeerSet::notify(const std::vector<std::string>& before) {
  std::vector<std::string> after;
  {
    std::lock_guard lk(mu_);
    after = members_locked();
  }
  if (after == before) return;
  std::string list;
  for (const auto& m : after) list += (list.empty() ? "" : ", ") + m;
  spdlog::info("{} members now: {}", kind_, list);
  if (on_change_) on_change_(after);
}

void PeerSet::on_health(const std::string& writer, const std::string& service_id, const std::string& service_kind) {
  std::vector<std::string> before;
  {
    std::lock_guard lk(mu_);
    before = members_locked();
    if (service_kind != kind_) return;
    service_of_[writer] = service_id;
    alive_.insert(writer);  // it just wrote: alive
  }
  notify(before);
}

void PeerSet::on_writer(const std::string& writer, bool alive) {
  std::vector<std::string> before;
  {
    std::lock_guard lk(mu_);
    before = members_locked();
    if (alive)
      alive_.insert(writer);
    else
      alive_.erase(writer);
  }
  notify(before);
}

}  // namespace roadfleet::services
