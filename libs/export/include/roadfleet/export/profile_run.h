#pragma once
// A uniformly spaced stretch of one road lane's profile: one section's consensus, or a
// road's sections joined by chainage. What the ERD files, the IRI report intervals and the
// GIS point files (erd.h, iri_report.h, profile_points.h) are written from.
//
// Joining a road's sections (road_profile_runs), per road_id and direction, in chainage
// order:
//  - Each section's profile has its own datum (any datum, long wavelengths removed;
//    docs/decisions.md D3), so every following section is shifted by a constant to continue
//    the previous one's level: its first sample is put where the previous section's last
//    step, extended, would reach. The shape within each section is unchanged, so only the
//    IRI over a join can differ from the sections' own.
//  - A gap (no section with a profile, or a clipped road end) longer than 1.5 spacings ends
//    the run; the next section starts a new one. Runs are never bridged by interpolation:
//    an invented stretch would carry an invented IRI.
//  - Samples of a following section that lie within half a spacing of, or before, the last
//    joined sample (overlap) are dropped; the following ones go on the run's grid, one
//    spacing after the last (the grids of a road's sections coincide: the pipeline's
//    consensus grid; otherwise a shift of at most half a spacing).
//  - A section whose spacing differs from the run's (by more than 1e-6 relative) starts a
//    new run.
// A section's own profile (section_run) must be uniform: chainage_m is taken as
// start + k * spacing when every interval is within 1e-6 relative of the median one;
// otherwise it is resampled (linear) onto the median spacing.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "roadfleet/export/section_export.h"

namespace roadfleet {

struct ProfileRun {
  std::string road_id;
  std::string direction;  ///< "fwd" or "rev"
  double start_m = 0.0;   ///< road chainage of elevation_m[0]
  double spacing_m = 0.0;
  std::vector<double> elevation_m;
  /// The sections joined, in order, and the index of each one's first sample.
  std::vector<std::string> section_ids;
  std::vector<std::size_t> section_first_sample;

  std::size_t size() const { return elevation_m.size(); }
  double chainage_at(std::size_t k) const { return start_m + spacing_m * static_cast<double>(k); }
  /// Chainage of the last sample.
  double end_m() const { return elevation_m.empty() ? start_m : chainage_at(elevation_m.size() - 1); }
  std::vector<double> chainage_m() const;
  /// The section that sample k belongs to.
  const std::string& section_at(std::size_t k) const;
};

/// One section's profile as a run. Throws std::invalid_argument naming the section if it has
/// no profile, fewer than 2 samples, chainage_m / elevation_m of different lengths, or
/// chainages that are not finite and increasing.
ProfileRun section_run(const SectionExport& section);

/// The sections with a profile joined per road_id and direction (header comment), ordered by
/// road_id, then fwd before rev, then chainage. Sections without a profile are skipped.
/// Throws as section_run.
std::vector<ProfileRun> road_profile_runs(std::span<const SectionExport> sections);

}  // namespace roadfleet
