#include "roadfleet/fleet_solver/section_share.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include "roadfleet/services/rendezvous.h"

namespace roadfleet::services {

ShareBy parse_share_by(const std::string& text) {
  if (text == "none") return ShareBy::kNone;
  if (text == "road") return ShareBy::kRoad;
  if (text == "section") return ShareBy::kSection;
  throw std::invalid_argument("'" + text + "': expected none, road or section");
}

std::string_view road_of_section(std::string_view section_id) {
  const auto last = section_id.rfind('/');
  if (last == std::string_view::npos || last == 0) return section_id;
  const auto before = section_id.rfind('/', last - 1);
  if (before == std::string_view::npos) return section_id;
  return section_id.substr(0, before);
}

std::string pass_set_digest(std::vector<std::string> pass_ids) {
  std::sort(pass_ids.begin(), pass_ids.end());
  std::string joined;
  for (const auto& id : pass_ids) joined += id + '\n';
  const std::uint64_t h = rendezvous_weight(joined, "passes");
  static const char* digits = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 0; i < 16; ++i) out[15 - i] = digits[(h >> (4 * i)) & 0xF];
  return out;
}

SectionShare::SectionShare(std::string self, ShareBy by) : self_(std::move(self)), by_(by), members_{self_} {}

void SectionShare::set_members(std::vector<std::string> members) {
  if (std::find(members.begin(), members.end(), self_) == members.end()) members.push_back(self_);
  std::sort(members.begin(), members.end());
  members.erase(std::unique(members.begin(), members.end()), members.end());
  std::lock_guard lk(mu_);
  members_ = std::move(members);
}

std::vector<std::string> SectionShare::members() const {
  std::lock_guard lk(mu_);
  return members_;
}

std::string SectionShare::section_owner(std::string_view section_id) const {
  if (by_ == ShareBy::kNone) return self_;
  const std::string_view key = by_ == ShareBy::kRoad ? road_of_section(section_id) : section_id;
  std::lock_guard lk(mu_);
  return rendezvous_owner(key, members_);
}

bool SectionShare::owns_section(std::string_view section_id) const { return section_owner(section_id) == self_; }

bool SectionShare::owns_pass(std::string_view pass_id) const {
  if (by_ == ShareBy::kNone) return true;
  std::lock_guard lk(mu_);
  return rendezvous_owner(pass_id, members_) == self_;
}

}  // namespace roadfleet::services
