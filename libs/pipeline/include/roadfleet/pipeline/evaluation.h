#pragma once
// Accuracy of a solve against the truth of a simulated scenario (docs/accuracy.md):
// per section, the consensus profile vs the true profile on the same chainage grid:
// band error and band correlation in 0.5-30 m (signal/band_pass.h), and the IRI error
// |IRI(estimate) - IRI(true)| / IRI(true), the true IRI computed by the same code over
// the same stretch [start_m, end_m] of the true profile; and the IRI-filtered
// cross-correlation (roughness/iri_filtered_correlation.h, AASHTO R 56: >= 0.90 is
// "accurate") at the best offset within +-3 m, the truth read over [start - 3, end + 3].
#include <filesystem>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "roadfleet/road/road_profile.h"

namespace roadfleet {

struct SectionEvaluation {
  std::string section_id;
  double start_m = 0.0, end_m = 0.0;
  std::string status;
  double band_error = std::numeric_limits<double>::quiet_NaN();
  double band_correlation = std::numeric_limits<double>::quiet_NaN();
  double iri_estimate_m_per_km = std::numeric_limits<double>::quiet_NaN();
  double iri_true_m_per_km = std::numeric_limits<double>::quiet_NaN();
  double iri_error = std::numeric_limits<double>::quiet_NaN();  ///< relative
  /// Chainage error of the estimate: the shift d (|d| <= kMaxChainageOffset_m, 0.05 m
  /// steps) for which truth(x + d) correlates best with estimate(x), and that
  /// correlation. Diagnostic only: band_error and band_correlation are at d = 0.
  double chainage_offset_m = std::numeric_limits<double>::quiet_NaN();
  double shifted_band_correlation = std::numeric_limits<double>::quiet_NaN();
  /// IRI-filtered cross-correlation rho at the best offset (|offset| <= 3 m, 0.05 m
  /// steps) and that offset: truth(x + offset) matches estimate(x), the datum error.
  double iri_filtered_correlation = std::numeric_limits<double>::quiet_NaN();
  double iri_filtered_offset_m = std::numeric_limits<double>::quiet_NaN();
};

inline constexpr double kMaxChainageOffset_m = 3.0;

struct EvaluationSummary {
  std::vector<SectionEvaluation> sections;  ///< evaluated sections (truth available, profile present)
  std::size_t sections_without_profile = 0;
  double median_band_error = 0, worst_band_error = 0;
  double median_band_correlation = 0, worst_band_correlation = 0;  ///< worst = lowest
  double median_iri_error = 0, worst_iri_error = 0;
  double worst_chainage_offset_m = 0;        ///< largest |chainage_offset_m|
  double worst_shifted_band_correlation = 0;  ///< lowest
  double median_iri_filtered_correlation = 0, worst_iri_filtered_correlation = 0;  ///< worst = lowest
};

/// One section: estimate (chainage increasing, uniform spacing) vs truth; the IRI of both
/// over the estimate's chainage range, in the direction of travel (`reverse`: towards
/// lower chainage), with default IriOptions.
/// IRI of a profile on increasing chainage, in the direction of travel (reverse: from the
/// last sample to the first).
double iri_in_direction(std::span<const double> chainage_m, std::span<const double> elevation_m, bool reverse);

SectionEvaluation evaluate_profile(const std::string& section_id, std::span<const double> chainage_m,
                                   std::span<const double> elevation_m, const RoadProfile& truth,
                                   bool reverse = false);

/// A pass segment's chainage error (m): the median over its samples of its map-matched
/// front chainage minus the true one (truth indexed by the pass's samples, the segment's
/// first at first_sample); NaN without a common sample.
double chainage_error_m(std::span<const double> front_chainage_m, std::span<const double> true_chainage_m,
                        std::size_t first_sample);

/// Medians and worst values over `sections`.
EvaluationSummary summarise(std::vector<SectionEvaluation> sections);

/// Reads OUT/sections.csv (columns found by header name: section_id, road_id, direction,
/// start_m, end_m required, status optional) and OUT/profiles/*.csv of a solve and TRUTH/profile_<road>_<dir>.csv
/// (rev sections fall back to the fwd truth only if `rev_uses_fwd_truth`). Throws
/// std::runtime_error naming file and line on malformed input.
EvaluationSummary evaluate_solve(const std::filesystem::path& solve_dir, const std::filesystem::path& truth_dir,
                                 bool rev_uses_fwd_truth = false);

/// `chainage_m,elevation_m` CSV (header required) as a uniform RoadProfile; throws naming file/line.
RoadProfile read_profile_csv(const std::filesystem::path& path);

/// CSV of the evaluation: section_id,start_m,end_m,status,band_error,band_correlation,
/// iri_estimate_m_per_km,iri_true_m_per_km,iri_error,chainage_offset_m,shifted_band_correlation,
/// iri_filtered_correlation,iri_filtered_offset_m.
void write_evaluation_csv(const std::filesystem::path& path, const EvaluationSummary& summary);

}  // namespace roadfleet
