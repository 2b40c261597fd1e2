#pragma once
// What solving one section produces (solve_section, section_solver.h): status, the
// consensus profile on the section, IRI and ISO 8608 class, and the new calibration
// estimates for the section's uncalibrated vehicles (the caller merges them into its
// CalibrationBook, merge_calibrations).
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "roadfleet/geo/road_network.h"
#include "roadfleet/pipeline/calibration_book.h"
#include "roadfleet/pipeline/iri_interval.h"
#include "roadfleet/pipeline/section_alignment.h"
#include "roadfleet/road/iso8608.h"

namespace roadfleet {

/// What became of a section. The names of to_string() are the `status` column of
/// sections.csv and the solver's state database (docs/formats.md).
enum class SectionStatus {
  solved,                 ///< consensus over the section's vehicles ("solved")
  fast_path,              ///< every vehicle calibrated: profiles inverted and averaged ("calibrated_fast_path")
  insufficient_vehicles,  ///< fewer distinct vehicles than the consensus needs; not published
  /// The passes disagree by more than PipelineConfig::max_disagreement: no profile (flagged,
  /// not averaged), no calibration taken from it.
  inconsistent_passes,
  no_data,                ///< no pass covers the section
  error,                  ///< the solve failed; SectionResult::message says why
};

/// Stable text of a status ("solved", "calibrated_fast_path", ...).
const char* to_string(SectionStatus status);
/// Inverse of to_string; std::nullopt for any other text.
std::optional<SectionStatus> parse_section_status(std::string_view text);

/// Flags on a published section (SectionResult::flags): its figures stand, with a caveat.
/// Fewer distinct vehicles than PipelineConfig::interval_min_vehicles: the bootstrap over
/// vehicles has too few to draw from, so its interval is less sure than its level says.
inline constexpr const char* kFlagFewVehicles = "few_vehicles";
/// The IRI interval is wider than PipelineConfig::max_relative_interval_width times the IRI.
inline constexpr const char* kFlagWideInterval = "wide_interval";

struct SectionResult;
struct PipelineConfig;
/// The flags (kFlag*) of a section with a profile; none without one.
std::vector<std::string> section_flags(const SectionResult& result, const PipelineConfig& config);

struct SectionResult {
  Section section;
  SectionStatus status = SectionStatus::no_data;
  std::string message;                 ///< detail for errors / insufficient data
  double spacing_m = 0.0;
  /// Shortest wavelength of the profile's band (PipelineConfig::profile_band_min_snr): the
  /// configured one, or longer where the passes are noisy; 0 before a solve.
  double profile_shortest_wavelength_m = 0.0;
  /// Consensus profile on the grid covering the section [start_m, end_m] (at a road end:
  /// what every pass covers of it, PipelineConfig::road_end_allowance_m), road chainage
  /// increasing for both directions, long wavelengths above the drift cut-off removed.
  std::vector<double> chainage_m, elevation_m;
  std::vector<double> spread_m;        ///< std across the aligned profiles per grid point
  /// Each pass's aligned profile on the same grid (mean of its axles for half-cars), for plots.
  std::vector<std::vector<double>> pass_profiles_m;
  double iri_m_per_km = std::numeric_limits<double>::quiet_NaN();
  /// The IRI the passes' sensor noise alone gives the fleet profile: its noise twin's
  /// (consensus/noise_twin.h) through the same parameters, band and stretch; NaN without.
  double iri_noise_m_per_km = std::numeric_limits<double>::quiet_NaN();
  /// The fleet profile's IRI before the noise twins corrected it (the noise's power taken
  /// out, PipelineConfig::subtract_noise_power; or scaled toward the passes' power,
  /// sprung_mass_pass_power, half_car_pass_power); iri_m_per_km where they did not.
  double iri_with_noise_m_per_km = std::numeric_limits<double>::quiet_NaN();
  /// The IRI of the fleet profile scaled to its passes' median power net of their noise
  /// twins' (signal/noise_power.h match_pass_power, weight 1): iri_m_per_km where that is
  /// what is reported (sprung_mass_pass_power; half_car_pass_power at a noise share of
  /// noise_share_to or more), a diagnosis elsewhere where asked for
  /// (PipelineConfig::report_noise_iri); NaN otherwise.
  double iri_pass_power_m_per_km = std::numeric_limits<double>::quiet_NaN();
  /// Its 90 % interval (iri_interval.h, docs/decisions.md D18); NaN without a profile.
  IriInterval iri_interval;
  std::vector<std::string> flags;  ///< kFlag*, on sections with a profile
  Iso8608Class iso_class = Iso8608Class::A;
  double gd_n0_m3 = std::numeric_limits<double>::quiet_NaN();
  std::size_t n_passes = 0;
  std::size_t n_vehicles = 0;
  std::vector<std::string> vehicle_ids;    ///< distinct, order of first appearance
  std::vector<PassAlignment> alignments;   ///< per pass segment
  /// Estimates this section produced for its uncalibrated vehicles (n_sections 1), not
  /// yet merged: the caller merges them into its book (merge_calibrations).
  std::vector<VehicleCalibration> calibrations;
  double objective = std::numeric_limits<double>::quiet_NaN();  ///< consensus J (fast path: J of the profiles)
  /// Half-car search with second starts (an earlier estimate, a diagnosis's): its cost with
  /// those vehicles put back at them over the cost found (ConsensusResult); NaN without.
  double alternative_start_cost_ratio = std::numeric_limits<double>::quiet_NaN();
  /// Half-car search: the wheels' restart from their start (D40) ended lower and was kept.
  bool wheel_restart_kept = false;
  double solve_seconds = 0.0;

  bool has_profile() const { return status == SectionStatus::solved || status == SectionStatus::fast_path; }
  /// The stretch the profile (and IRI) covers: the section's unless clipped at a road end.
  double reported_start_m() const { return chainage_m.empty() ? section.start_m : chainage_m.front(); }
  double reported_end_m() const { return chainage_m.empty() ? section.end_m : chainage_m.back(); }
};

}  // namespace roadfleet
