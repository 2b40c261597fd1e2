#pragma once
// Which sections and which acks are this fleet-solver's when several share the work
// (docs/decisions.md D26). DDS-free: the members (the live fleet-solvers, by service_id)
// come from DDS liveliness (services/common peer_watch.h); the decision is rendezvous
// hashing (rendezvous.h), so every solver that sees the same members agrees on the owner
// of every key without talking to the others, and when a solver dies only its share moves.
//
//  - A section belongs to the owner of its road (share_by road: all sections of a road,
//    whose passes and calibrations overlap most, on one solver) or of its own id
//    (share_by section: the finest split). share_by none: every section is ours.
//  - A pass's ack belongs to the owner of the pass id: one solver acks each pass, whatever
//    sections it covers (every solver stores every pass, so that a share can move).
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace roadfleet::services {

enum class ShareBy { kNone, kRoad, kSection };

/// "none", "road" or "section"; throws std::invalid_argument naming the value otherwise.
ShareBy parse_share_by(const std::string& text);

/// The road of a section id `<road_id>/<fwd|rev>/<index>` (the id itself if it has no two '/').
std::string_view road_of_section(std::string_view section_id);

/// The digest of a solve's pass set (order-free): 16 hex digits of a hash of the sorted
/// pass ids. SectionProfile.passes_digest; two revisions of a section with the same digest
/// are the same passes solved twice.
std::string pass_set_digest(std::vector<std::string> pass_ids);

class SectionShare {
 public:
  SectionShare(std::string self, ShareBy by);

  /// The live members (self is added if missing).
  void set_members(std::vector<std::string> members);
  std::vector<std::string> members() const;
  const std::string& self() const { return self_; }
  ShareBy by() const { return by_; }

  /// The member that solves `section_id`, and whether that is us.
  std::string section_owner(std::string_view section_id) const;
  bool owns_section(std::string_view section_id) const;
  /// The member that acks `pass_id`, and whether that is us (share_by none: us).
  bool owns_pass(std::string_view pass_id) const;

 private:
  const std::string self_;
  const ShareBy by_;
  mutable std::mutex mu_;
  std::vector<std::string> members_;
};

}  // namespace roadfleet::services
