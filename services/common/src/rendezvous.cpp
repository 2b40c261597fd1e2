#include "roadfleet/services/rendezvous.h"

namespace roadfleet::services {
namespace {

std::uint64_t fnv1a(std::uint64_t h, std::string_view s) {
  for (const unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::uint64_t mix(std::uint64_t z) {  // splitmix64's finaliser: spreads FNV's low-entropy bits
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

std::uint64_t rendezvous_weight(std::string_view key, std::string_view member) {
  std::uint64_t h = fnv1a(0xcbf29ce484222325ULL, key);
  h = fnv1a(h ^ 0xff, member);  // the separator keeps ("ab","c") and ("a","bc") apart
  return mix(h);
}

std::string rendezvous_owner(std::string_view key, const std::vector<std::string>& members) {
  const std::string* best = nullptr;
  std::uint64_t best_w = 0;
  for (const auto& m : members) {
    const std::uint64_t w = rendezvous_weight(key, m);
    if (!best || w > best_w || (w == best_w && m < *best)) best = &m, best_w = w;
  }
  return best ? *best : std::string();
}

}  // namespace roadfleet::services
