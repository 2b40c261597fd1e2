#pragma once
// Which member of a group takes a key: rendezvous (highest random weight) hashing. Every
// member that knows the same member set computes the same owner, without talking to the
// others; when a member leaves, only the keys it owned move (each to the member with the
// next highest weight), and when one joins it takes about 1/n of the keys from the others.
// DDS-free; the member set comes from DDS liveliness (peer_watch.h, docs/decisions.md D26).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace roadfleet::services {

/// The weight of (key, member): a 64-bit hash, the same on every host and build.
std::uint64_t rendezvous_weight(std::string_view key, std::string_view member);

/// The member with the highest weight for `key` (ties: the smaller name); "" if none.
std::string rendezvous_owner(std::string_view key, const std::vector<std::string>& members);

}  // namespace roadfleet::services
