#include "roadfleet/export/profile_run.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>

namespace roadfleet {

std::vector<double> ProfileRun::chainage_m() const {
  std::vector<double> x(elevation_m.size());
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = chainage_at(k);
  return x;
}

const std::string& ProfileRun::section_at(std::size_t k) const {
  static const std::string none;
  if (section_ids.empty()) return none;
  const auto it = std::upper_bound(section_first_sample.begin(), section_first_sample.end(), k);
  const std::size_t i = it == section_first_sample.begin() ? 0 : std::size_t(it - section_first_sample.begin()) - 1;
  return section_ids[std::min(i, section_ids.size() - 1)];
}

ProfileRun section_run(const SectionExport& s) {
  const auto fail = [&](const std::string& what) {
    throw std::invalid_argument("section " + s.section_id + ": " + what);
  };
  const std::size_t n = s.elevation_m.size();
  if (n == 0) fail("no profile");
  if (n < 2) fail("a profile needs at least 2 samples");
  if (s.chainage_m.size() != n) fail("chainage_m and elevation_m differ in length");
  std::vector<double> dx(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    dx[k] = s.chainage_m[k + 1] - s.chainage_m[k];
    if (!std::isfinite(s.chainage_m[k]) || !std::isfinite(s.chainage_m[k + 1]) || !(dx[k] > 0))
      fail("chainage_m must be finite and increasing (sample " + std::to_string(k + 1) + ")");
  }
  std::vector<double> sorted = dx;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double h = sorted[sorted.size() / 2];
  ProfileRun r;
  r.road_id = s.road_id;
  r.direction = s.direction;
  r.start_m = s.chainage_m.front();
  r.spacing_m = h;
  r.section_ids = {s.section_id};
  r.section_first_sample = {0};
  const bool uniform = std::all_of(dx.begin(), dx.end(), [&](double d) { return std::abs(d - h) <= 1e-6 * h; });
  if (uniform) {
    r.elevation_m = s.elevation_m;
    return r;
  }
  // Resample (linear) onto the median spacing over the same extent.
  const double len = s.chainage_m.back() - r.start_m;
  const std::size_t m = static_cast<std::size_t>(std::floor(len / h + 1e-9)) + 1;
  r.elevation_m.resize(m);
  std::size_t j = 0;
  for (std::size_t k = 0; k < m; ++k) {
    const double x = r.chainage_at(k);
    while (j + 2 < n && s.chainage_m[j + 1] < x) ++j;
    const double t = std::clamp((x - s.chainage_m[j]) / (s.chainage_m[j + 1] - s.chainage_m[j]), 0.0, 1.0);
    r.elevation_m[k] = s.elevation_m[j] + t * (s.elevation_m[j + 1] - s.elevation_m[j]);
  }
  return r;
}

std::vector<ProfileRun> road_profile_runs(std::span<const SectionExport> sections) {
  // (road_id, fwd before rev, start) -> run of the section.
  std::vector<std::tuple<std::string, int, double, ProfileRun>> pieces;
  for (const auto& s : sections) {
    if (!s.has_profile()) continue;
    ProfileRun r = section_run(s);
    pieces.emplace_back(r.road_id, r.direction == "fwd" ? 0 : (r.direction == "rev" ? 1 : 2), r.start_m, std::move(r));
  }
  std::stable_sort(pieces.begin(), pieces.end(), [](const auto& a, const auto& b) {
    return std::tie(std::get<0>(a), std::get<1>(a), std::get<2>(a)) <
           std::tie(std::get<0>(b), std::get<1>(b), std::get<2>(b));
  });
  std::vector<ProfileRun> runs;
  for (auto& piece : pieces) {
    ProfileRun& next = std::get<3>(piece);
    if (!runs.empty()) {
      ProfileRun& run = runs.back();
      const double h = run.spacing_m;
      const bool same_lane = run.road_id == next.road_id && run.direction == next.direction;
      const bool same_spacing = std::abs(next.spacing_m - h) <= 1e-6 * h;
      // First sample of `next` beyond the run's last one (overlap dropped).
      std::size_t first = 0;
      while (first < next.size() && next.chainage_at(first) < run.end_m() + 0.5 * h) ++first;
      const bool contiguous = first < next.size() && next.chainage_at(first) - run.end_m() <= 1.5 * h;
      if (same_lane && same_spacing && contiguous) {
        const std::size_t n = run.size();
        const double last = run.elevation_m[n - 1];
        const double slope = n >= 2 ? (last - run.elevation_m[n - 2]) / h : 0.0;
        const double shift = last + slope * h - next.elevation_m[first];
        // The joined samples are placed on the run's grid (the chainages agree within
        // half a spacing; grids of a road's sections are the same in practice).
        run.section_ids.push_back(next.section_ids.front());
        run.section_first_sample.push_back(n);
        for (std::size_t k = first; k < next.size(); ++k) run.elevation_m.push_back(next.elevation_m[k] + shift);
        continue;
      }
    }
    runs.push_back(std::move(next));
  }
  return runs;
}

}  // namespace roadfleet
