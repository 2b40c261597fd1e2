#pragma once
// A PeerSet fed by DDS: a fleet/health reader whose writer events (unmatched, liveliness
// lost or regained) and samples (service_id, service_kind) keep the live members of one
// service kind. The liveliness lease is rf_health_writer's (config/dds/qos_profiles.xml):
// a SIGKILLed service leaves the set within it (docs/decisions.md D26).
#include <memory>
#include <string>

#include "roadfleet.h"
#include "roadfleet/services/peer_set.h"
#include "roadfleet/transport/endpoint.h"

namespace roadfleet::services {

class PeerWatch {
 public:
  PeerWatch(const transport::Participant& participant, const std::string& kind, const std::string& self_id,
            PeerSet::Changed on_change = {});
  const PeerSet& peers() const { return peers_; }

 private:
  PeerSet peers_;
  transport::WatchingSubscriber<fleet::Health> health_;
};

}  // namespace roadfleet::services
