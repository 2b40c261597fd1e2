#include "roadfleet/services/peer_watch.h"

namespace roadfleet::services {

PeerWatch::PeerWatch(const transport::Participant& participant, const std::string& kind, const std::string& self_id,
                     PeerSet::Changed on_change)
    : peers_(kind, self_id, std::move(on_change)),
      health_(
          participant, transport::topics::kHealth,
          [this](const fleet::Health& h, const transport::WriterId& w) {
            if (h.state() == "stopping")  // leaving: its share goes to the others now
              peers_.on_writer(w, false);
            else
              peers_.on_health(w, h.service_id(), h.service_kind());
          },
          [this](const transport::WriterId& w, bool alive) { peers_.on_writer(w, alive); }) {}

}  // namespace roadfleet::services
