#pragma once
// IRI at the usual report intervals: 10 m, 100 m and 0.1 mile (160.9344 m), in m/km and in/mi
// (1 m/km = 63.36 in/mi), computed from a profile run (profile_run.h: a section's profile or
// a road's sections joined) with libs/roughness (iri_segments: ASTM E1926 Golden Car, 250 mm
// moving average, the options the pipeline reports a section's IRI with by default).
//
// Intervals are aligned on road chainage: they start at multiples of the interval length
// (the first at or after the run's first sample, within 1e-6 m) so that reports of
// different campaigns, lanes and runs line up; only complete intervals are reported (ASTM
// E1926). A section's profile samples cover [start, end) of the section, so a run stops one
// spacing short of its last boundary: when it ends within one spacing of a boundary, its
// last step is extended linearly to it (0.05 m of a 10 m interval at the default grid). The Golden Car starts from the ASTM initial state at the first interval and is
// carried across intervals, so a 100 m interval of a joined road can differ slightly from
// the section's own IRI, which starts afresh at the section's start.
//
// CSV (iri_report_csv): road_id,direction,interval_m,start_m,end_m,iri_m_per_km,iri_in_per_mi,
// section_id (the section holding the interval's start); numbers %.10g for chainage, %.6g
// for IRI.
#include <array>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "roadfleet/export/profile_run.h"

namespace roadfleet {

inline constexpr double kMetresPerMile = 1609.344;
/// in/mi per m/km: (1 m / 0.0254 m/in) / (1 km / 1.609344 km/mi).
inline constexpr double kInPerMiPerMPerKm = 1609.344 / 25.4;

struct IriReportInterval {
  std::string_view name;  ///< file name part: "10m", "100m", "0.1mi"
  double length_m;
};
inline constexpr std::array<IriReportInterval, 3> kIriReportIntervals{
    {{"10m", 10.0}, {"100m", 100.0}, {"0.1mi", 0.1 * kMetresPerMile}}};

struct IriIntervalRow {
  std::string road_id, direction, section_id;
  double interval_m = 0.0;
  double start_m = 0.0, end_m = 0.0;
  double iri_m_per_km = 0.0;
  double iri_in_per_mi() const { return iri_m_per_km * kInPerMiPerMPerKm; }
};

/// IRI per interval of `interval_m` over the run (header comment); empty if the run holds no
/// complete aligned interval. Throws std::invalid_argument if interval_m <= 0.
std::vector<IriIntervalRow> iri_intervals(const ProfileRun& run, double interval_m);

/// The CSV of the header comment, header line and one row per interval of every run.
std::string iri_report_csv(std::span<const ProfileRun> runs, double interval_m);

}  // namespace roadfleet
