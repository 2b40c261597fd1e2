#include "roadfleet/export/iri_report.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "roadfleet/roughness/iri.h"

namespace roadfleet {
namespace {

std::string num(double v, int precision) {
  if (!std::isfinite(v)) return "";
  char b[40];
  std::snprintf(b, sizeof b, "%.*g", precision, v);
  return b;
}

}  // namespace

std::vector<IriIntervalRow> iri_intervals(const ProfileRun& run, double interval_m) {
  if (!(interval_m > 0) || !std::isfinite(interval_m))
    throw std::invalid_argument("iri_intervals: interval_m must be positive");
  std::vector<IriIntervalRow> rows;
  if (run.size() < 2) return rows;
  // First multiple of the interval at or after the first sample (1e-6 m: a section that
  // starts on a boundary starts its first interval there).
  const double first = std::ceil((run.start_m - 1e-6) / interval_m) * interval_m;
  const double start = std::max(first, run.start_m);
  std::vector<double> x = run.chainage_m(), z = run.elevation_m;
  // A section's samples cover [start, end): the run's last interval ends one spacing after
  // its last sample. Extend the last step linearly by that one spacing (header comment).
  const double h = run.spacing_m, last_end = start + std::floor((run.end_m() + h - start) / interval_m + 1e-9) * interval_m;
  if (last_end > run.end_m() + 1e-9 && last_end <= run.end_m() + h + 1e-6) {
    const std::size_t n = z.size();
    x.push_back(last_end);
    z.push_back(z[n - 1] + (z[n - 1] - z[n - 2]) / h * (last_end - x[n - 1]));
  }
  if (start + interval_m > x.back() + 1e-9) return rows;
  for (const IriSegment& seg : iri_segments(x, z, interval_m, start)) {
    IriIntervalRow r;
    r.road_id = run.road_id;
    r.direction = run.direction;
    r.interval_m = interval_m;
    r.start_m = seg.start_m;
    r.end_m = seg.end_m;
    r.iri_m_per_km = seg.iri_m_per_km;
    const double k = std::floor((seg.start_m - run.start_m) / run.spacing_m + 0.5);
    r.section_id = run.section_at(static_cast<std::size_t>(std::max(0.0, k)));
    rows.push_back(std::move(r));
  }
  return rows;
}

std::string iri_report_csv(std::span<const ProfileRun> runs, double interval_m) {
  std::string o = "road_id,direction,interval_m,start_m,end_m,iri_m_per_km,iri_in_per_mi,section_id\n";
  for (const auto& run : runs)
    for (const auto& r : iri_intervals(run, interval_m))
      o += r.road_id + ',' + r.direction + ',' + num(r.interval_m, 10) + ',' + num(r.start_m, 10) + ',' +
           num(r.end_m, 10) + ',' + num(r.iri_m_per_km, 6) + ',' + num(r.iri_in_per_mi(), 6) + ',' + r.section_id +
           '\n';
  return o;
}

}  // namespace roadfleet
