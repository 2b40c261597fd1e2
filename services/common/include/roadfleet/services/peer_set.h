#pragma once
// The live members of one service kind (e.g. every fleet-solver of the domain), as DDS
// tells it, without DDS (peer_watch.h feeds it): a member is a fleet/health writer whose
// last sample named a service of that kind, while DDS holds the writer matched and alive
// (liveliness lease of rf_health_writer, config/dds/qos_profiles.xml). Writers are known by
// their DDS id, members by their service_id; the own service is always a member. Thread-safe.
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

namespace roadfleet::services {

class PeerSet {
 public:
  using Changed = std::function<void(const std::vector<std::string>& members)>;
  /// `on_change` runs (outside the lock) after every change of the member set.
  PeerSet(std::string kind, std::string self_id, Changed on_change = {});

  /// A fleet/health sample from `writer`: service `service_id` of `service_kind`.
  void on_health(const std::string& writer, const std::string& service_id, const std::string& service_kind);
  /// DDS says `writer` is alive (matched, liveliness regained) or gone (unmatched, lease lost).
  void on_writer(const std::string& writer, bool alive);

  /// The members, sorted (self included).
  std::vector<std::string> members() const;
  const std::string& self() const { return self_; }

 private:
  std::vector<std::string> members_locked() const;
  void notify(const std::vector<std::string>& before);

  const std::string kind_, self_;
  Changed on_change_;
  mutable std::mutex mu_;
  std::map<std::string, std::string> service_of_;  // writer -> service_id (of our kind)
  std::set<std::string> alive_;                    // writers DDS holds alive
};

}  // namespace roadfleet::services
