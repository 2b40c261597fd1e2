#pragma once
// Registration of a section's passes to each other and the section's chainage datum.
//
// Input: every pass's profile on the section's common grid (inverted with the best
// parameters known before the consensus; the road dominates it, not the parameters).
//  1. Each pass is aligned (alignment.h align_profiles) to a reference: round 1 a
//     reference pass (of a few vehicles' longest segments, the one the others agree with
//     best), later rounds the mean of the aligned profiles.
//  2. False peaks: map matching leaves passes within about a metre of each other, so an
//     offset farther than max(kOutlierOffset_m, 4 MAD) from the fleet's median found with
//     a weaker correlation than the fleet's median is searched again in a narrow window
//     (+-kOutlierOffset_m) around the median. A pass that really is shifted correlates as
//     well as the others at its offset and keeps it.
//  2b. Far offsets (AlignmentOptions::far_max_lag_m, before step 2): a GNSS error correlated
//     over tens of seconds is nearly constant over a pass, so a pass's chainage can err by
//     2-3 sigma (10-15 m at 5 m), two passes' by more than max_lag_m apart: the true peak lies
//     outside the window and the pass takes a false one inside it (seen 581-610: sprung-mass
//     sections 10-19 % low from 1-3 passes of 11-24 placed 8-12 m off). Every pass that
//     correlates worse than the fleet's median (or has no peak) is searched again, against
//     the mean of the other aligned passes, in +-far_max_lag_m, and takes a peak there only if it
//     correlates at least as well as the fleet's median: a wider window alone gives every
//     pass more false peaks to take (581-610 with max_lag_m 20: sections lost).
//  3. Datum: each pass's map-matched chainage errs independently (~0.3-0.5 m with 3 m GPS
//     over tens of fixes), so the fleet's mean offset over the passes within
//     kOutlierOffset_m of the median is the best absolute chainage the GPS gives (the
//     mean's variance is pi/2 smaller than the median's). Offsets are reported relative
//     to it.
//  4. A chainage-varying residual per pass against the mean of the aligned passes
//     (align_profiles_windowed).
// A pass whose peak is invalid keeps offset 0 and no datum correction.
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "roadfleet/consensus/fleet_data.h"
#include "roadfleet/pipeline/pipeline_config.h"

namespace roadfleet {

/// Alignment offsets farther than this from the fleet's median may be false peaks.
inline constexpr double kOutlierOffset_m = 2.0;

struct PassAlignment {
  std::string pass_id;
  std::string vehicle_id;
  double offset_m = 0.0;      ///< subtracted from the pass's chainage (relative to the fleet datum)
  double correlation = 0.0;   ///< peak normalised correlation (band alignment.band)
  bool valid = false;         ///< false: peak on the window edge / no overlap; offset 0 used
};

struct SectionAlignment {
  /// Per pass: offset relative to the datum, correlation, validity (ids left empty).
  std::vector<PassAlignment> passes;
  /// Per pass, the residual offset (m) at every grid point, in the frame x = c - offset.
  std::vector<std::vector<double>> residual_m;
  /// Fleet mean of the valid raw offsets: the datum shift applied to valid passes.
  double datum_offset_m = 0.0;
  std::size_t reference_pass = 0;  ///< round 1's reference (index into the profiles)
};

/// A stretch of the profiles' grid, in metres from its point 0 (default: empty).
struct GridStretch {
  double lo_m = std::numeric_limits<double>::infinity();
  double hi_m = -std::numeric_limits<double>::infinity();
};

/// Aligns `profiles` (one per pass, same grid of spacing_m, NaN where not covered);
/// `reference` is the index of the round-1 reference pass. A far offset (step 2b) is taken
/// only if the pass, moved by it, still covers `must_cover` (where the section is solved).
SectionAlignment align_section(const std::vector<std::vector<double>>& profiles, double spacing_m,
                               std::size_t reference, const AlignmentOptions& options, const GridStretch& must_cover = {});

/// The same, the round-1 reference chosen among `reference_candidates` (indices into
/// profiles): the one the other passes correlate best with (median peak correlation; equal
/// medians, which few passes make common since a pair's correlation counts for both: the
/// higher mean, then the earlier candidate). Why:
/// a pass inverted with parameters far from its vehicle's is not the road's shape, and
/// every pass aligned to it in round 1 may take a false peak the later rounds keep
/// (held-out S407's reverse lane: the slowest pass was a bus inverted with the nominal
/// truck; the cars settled 6.5 m from the buses and trucks, registration error 3.5 m rms).
SectionAlignment align_section(const std::vector<std::vector<double>>& profiles, double spacing_m,
                               std::span<const std::size_t> reference_candidates, const AlignmentOptions& options,
                               const GridStretch& must_cover = {});

/// Round-1 reference candidates: each vehicle's longest segment (most samples: the
/// slowest, least noise per metre), longest first, at most `count`; equal lengths in
/// pass_id order, so that the choice does not depend on the order the passes came in (the
/// fleet-solver's and fleetctl solve's differ). `samples[p]`, `vehicle[p]`, `pass_id[p]`
/// per pass.
std::vector<std::size_t> reference_candidates(std::span<const std::size_t> samples,
                                              std::span<const std::size_t> vehicle,
                                              std::span<const std::string> pass_id, std::size_t count);

/// Moves every pass's front chainage into the aligned frame: c -> c - offset - residual(c)
/// (offset relative to the datum for valid passes; the raw frame otherwise).
/// grid_start_m is the chainage of the profiles' grid point 0.
void apply_section_alignment(const SectionAlignment& alignment, double grid_start_m, double spacing_m,
                             std::vector<FleetPassInput>& passes);

/// The profile shifted so that out(x) = in(x + offset_m) (NaN where not covered).
std::vector<double> shifted_profile(const std::vector<double>& in, double spacing_m, double offset_m);

/// Linear interpolation of (grid_start_m + j spacing_m, y_j) at x; NaN outside.
double interpolate_on_grid(const std::vector<double>& y, double grid_start_m, double spacing_m, double x);

}  // namespace roadfleet
