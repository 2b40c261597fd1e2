#include "roadfleet/fleet_solver/section_passes.h"

#include <algorithm>
#include <map>
#include <numeric>

#include "roadfleet/services/pass_convert.h"

namespace roadfleet::services {

std::optional<std::int64_t> pass_start_ns(const std::string& pass_id) {
  const auto at = pass_id.rfind('@');
  if (at == std::string::npos) return std::nullopt;
  try {
    return utc_to_unix_ns(pass_id.substr(at + 1));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::vector<PassSegment> within_window(std::vector<PassSegment> segs, double window_days) {
  if (!(window_days > 0)) return segs;
  std::optional<std::int64_t> newest;
  for (const auto& s : segs)
    if (const auto t = pass_start_ns(s.pass_id)) newest = std::max(newest.value_or(*t), *t);
  if (!newest) return segs;
  const auto oldest = *newest - static_cast<std::int64_t>(window_days * 86400.0 * 1e9);
  std::erase_if(segs, [&](const PassSegment& s) {
    const auto t = pass_start_ns(s.pass_id);
    return t && *t < oldest;
  });
  return segs;
}

std::vector<PassSegment> select_section_passes(std::vector<PassSegment> segs, double window_days,
                                               std::size_t max_passes) {
  segs = within_window(std::move(segs), window_days);
  if (max_passes == 0 || segs.size() <= max_passes) return segs;
  // Newest first (a start that does not parse counts as oldest; ties: later arrival first).
  std::vector<std::int64_t> start(segs.size());
  for (std::size_t i = 0; i < segs.size(); ++i) start[i] = pass_start_ns(segs[i].pass_id).value_or(INT64_MIN);
  std::vector<std::size_t> order(segs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return start[a] != start[b] ? start[a] > start[b] : a > b;
  });
  // Rank of each pass among its vehicle's passes (0: the vehicle's newest); take by rank, then recency.
  std::map<std::string, std::size_t> seen;
  std::vector<std::size_t> rank(segs.size());
  for (std::size_t i : order) rank[i] = seen[segs[i].vehicle_id]++;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return rank[a] < rank[b]; });
  order.resize(max_passes);
  std::sort(order.begin(), order.end());  // arrival order
  std::vector<PassSegment> out;
  out.reserve(max_passes);
  for (std::size_t i : order) out.push_back(std::move(segs[i]));
  return out;
}

}  // namespace roadfleet::services
