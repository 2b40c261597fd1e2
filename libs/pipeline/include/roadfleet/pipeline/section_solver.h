#pragma once
// From map-matched passes to per-section profiles: the core shared by `fleetctl solve`
// and the fleet-solver service.
//
//  1. segment_pass: map matching (geo/map_matching.h) gives every sample of a pass a
//     front-axle chainage; the pass is cut per section it covers, keeping up to
//     section_margin_m on each side, so the inverse's settling and the filter edges fall
//     outside the section. A segment must cover the section plus min_coverage_margin_m.
//  2. solve_section, per section:
//     - each segment's profile is inverted with the vehicle's calibration (or the
//       nominal Table 4 / Figure 3 parameters) and registered against a reference by
//       cross-correlation (alignment.h): the chainage of the segment is shifted by the
//       offset found, offsets are re-centred on their median (the fleet's median GPS
//       offset is the datum);
//     - >= min_distinct_vehicles distinct vehicles, not all calibrated: fleet consensus
//       (consensus.h), calibrated vehicles as anchors; the parameters found for the
//       others go to the CalibrationBook;
//     - every vehicle calibrated (and config.fast_path): direct inversion with the known
//       parameters and the mean of the profiles, no search ("calibrated_fast_path");
//     - otherwise "insufficient_vehicles" (no profile).
//     Then drift removal (remove_drift, cut-off drift_cutoff_wavelength_m), the profile on
//     the grid covering [start_m, end_m], IRI (Sayers, ASTM E1926) of that stretch and the
//     ISO 8608 class from its PSD.
//  3. solve_offline: every section with data, in an order that lets calibrations carry:
//     sections with the most distinct vehicles first.
//
// The inverse runs on the segment's samples (section plus margins): the consensus builds
// its own band-limited, detrended body kinematics from FleetPassInput, and the fast path
// uses the same preparation so both paths see identical data. The body detrend over a
// 140 m segment (quadratic in time) acts at wavelengths of the segment length, far
// longer than the IRI band (see drift_removal.h for the 100 m cut-off).
#include <chrono>
#include <cstddef>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "roadfleet/geo/map_matching.h"
#include "roadfleet/geo/road_network.h"
#include "roadfleet/passfile/pass.h"
#include "roadfleet/pipeline/pipeline_config.h"
#include "roadfleet/road/iso8608.h"
#include "roadfleet/vehicle/vehicle.h"

namespace roadfleet {

/// The part of one map-matched pass that covers one section plus margins.
struct PassSegment {
  std::string pass_id;
  std::string vehicle_id;
  VehicleModel model = VehicleModel::half_car;
  std::string section_id;
  double dt_s = 0.0;
  std::size_t first_sample = 0;          ///< index of samples[0] in the pass
  std::vector<double> accel_mps2;        ///< body (CG) vertical acceleration
  std::vector<double> pitch_rate_radps;  ///< half-car only
  std::vector<double> front_chainage_m;  ///< road chainage of the front axle per sample, monotonic
  bool forward = true;                   ///< chainage grows with time
  double wheelbase_m = 0.0;              ///< half-car: rear axle placement (resolve_wheelbase, wheelbase.h)
  double max_speed_mps = 0.0;            ///< highest speed over the segment: band-limit cut-off
  double match_residual_rms_m = 0.0;     ///< map matching's along-road residual
  /// Set by solve_section: subtracted from front_chainage_m before the consensus.
  double alignment_offset_m = 0.0;
};

/// Map matches the pass and cuts it into segments, one per section it covers (in time
/// order). A half-car's wheelbase is choose_pass_wheelbase's (wheelbase.h: known vehicle
/// > config > pass header > estimate > default). Problems that do not stop the pass (no
/// span, section only partly covered, a given wheelbase disagreeing with the estimate)
/// are appended to *warnings. Throws std::invalid_argument if the pass has no GPS fix.
std::vector<PassSegment> segment_pass(const RoadNetwork& net, const Pass& pass, const PipelineConfig& config,
                                      std::vector<std::string>* warnings = nullptr);
/// Same with a projector built once for many passes.
std::vector<PassSegment> segment_pass(const NetworkProjector& projector, const Pass& pass,
                                      const PipelineConfig& config, std::vector<std::string>* warnings = nullptr);

/// Calibration of one vehicle as known to the pipeline.
struct VehicleCalibration {
  std::string vehicle_id;
  VehicleModel model = VehicleModel::half_car;
  /// Half-car: ms is the consensus' reference mass (the common scale is not identifiable,
  /// every ratio is); sprung mass: (m/k, 1) unless given by the operator.
  Vehicle parameters;
  std::size_t n_sections = 0;   ///< sections whose consensus contributed
  double objective = 0.0;       ///< consensus J of the latest contributing section
  bool known = false;           ///< given by the operator: fixed, never refined
};

/// Calibrations carried across sections. A vehicle counts as calibrated once it is
/// known or `calibrate_sections` consensus solves contributed to it; before that each
/// new section's estimate is merged (CalibrationMerge). Not thread-safe: callers that
/// share a book between threads lock around it.
class CalibrationBook {
 public:
  explicit CalibrationBook(std::size_t calibrate_sections = 1, CalibrationMerge merge = CalibrationMerge::running_mean);

  /// Operator-supplied parameters (vehicles.yaml): fixed, calibrated at once.
  void add_known(const Vehicle& vehicle);
  /// Merges the estimate of one section (n_sections of `estimate` is ignored; the book counts).
  void update(const VehicleCalibration& estimate);
  /// Replaces an entry as is (restoring a saved book, e.g. from the profile store).
  void set(const VehicleCalibration& calibration);

  const VehicleCalibration* find(std::string_view vehicle_id) const;
  bool is_calibrated(std::string_view vehicle_id) const;
  /// Every entry, by vehicle id.
  std::vector<VehicleCalibration> all() const;
  std::size_t size() const { return entries_.size(); }
  std::size_t calibrate_sections() const { return calibrate_sections_; }

 private:
  struct Entry {
    VehicleCalibration calibration;
    std::vector<double> sum_groups;  // running sums (log groups / m_over_k), weight n_sections
  };
  std::size_t calibrate_sections_;
  CalibrationMerge merge_;
  std::map<std::string, Entry, std::less<>> entries_;
};

/// A book with config.calibrate_sections and config.calibration_merge.
CalibrationBook make_calibration_book(const PipelineConfig& config);

inline constexpr const char* kStatusSolved = "solved";
inline constexpr const char* kStatusFastPath = "calibrated_fast_path";
inline constexpr const char* kStatusInsufficientVehicles = "insufficient_vehicles";
inline constexpr const char* kStatusNoData = "no_data";
inline constexpr const char* kStatusError = "error";

struct PassAlignment {
  std::string pass_id;
  std::string vehicle_id;
  double offset_m = 0.0;      ///< subtracted from the pass's chainage (after re-centring on the median)
  double correlation = 0.0;   ///< peak normalised correlation (band alignment.band)
  bool valid = false;         ///< false: peak on the window edge / no overlap; offset 0 used
};

struct SectionResult {
  Section section;
  std::string status = kStatusNoData;  ///< one of kStatus*
  std::string message;                 ///< detail for errors / insufficient data
  double spacing_m = 0.0;
  /// Consensus profile on the grid covering the section [start_m, end_m] (at a road end:
  /// what every pass covers of it, PipelineConfig::road_end_allowance_m), road chainage
  /// increasing for both directions, long wavelengths above the drift cut-off removed.
  std::vector<double> chainage_m, elevation_m;
  std::vector<double> spread_m;        ///< std across the aligned profiles per grid point
  /// Each pass's aligned profile on the same grid (mean of its axles for half-cars), for plots.
  std::vector<std::vector<double>> pass_profiles_m;
  double iri_m_per_km = std::numeric_limits<double>::quiet_NaN();
  Iso8608Class iso_class = Iso8608Class::A;
  double gd_n0_m3 = std::numeric_limits<double>::quiet_NaN();
  std::size_t n_passes = 0;
  std::size_t n_vehicles = 0;
  std::vector<std::string> vehicle_ids;    ///< distinct, order of first appearance
  std::vector<PassAlignment> alignments;   ///< per pass segment
  /// Estimates this section produced for its uncalibrated vehicles (already merged into the book).
  std::vector<VehicleCalibration> calibrations;
  double objective = std::numeric_limits<double>::quiet_NaN();  ///< consensus J (fast path: J of the profiles)
  double solve_seconds = 0.0;

  bool has_profile() const { return status == kStatusSolved || status == kStatusFastPath; }
  /// The stretch the profile (and IRI) covers: the section's unless clipped at a road end.
  double reported_start_m() const { return chainage_m.empty() ? section.start_m : chainage_m.front(); }
  double reported_end_m() const { return chainage_m.empty() ? section.end_m : chainage_m.back(); }
};

/// Solves one section from the segments that cover it (segments of other sections are
/// ignored). Never throws for data problems: status kStatusError and message instead.
SectionResult solve_section(const Section& section, std::span<const PassSegment> segments, CalibrationBook& book,
                            const PipelineConfig& config);

/// Progress of solve_offline: sections done of total, the section just finished.
using SolveProgress = std::function<void(std::size_t done, std::size_t total, const std::string& section_id)>;

struct SolveReport {
  /// Sections with at least one segment, in network order (RoadNetwork::all_sections).
  std::vector<SectionResult> sections;
  /// From map matching / segmenting, prefixed by pass id; wheelbase notes per vehicle
  /// (wheelbase.h), prefixed by `vehicle <id>`.
  std::vector<std::string> warnings;
  std::size_t passes = 0;             ///< passes given
  std::size_t passes_matched = 0;     ///< passes that produced at least one segment
  std::size_t segments = 0;
  double seconds = 0.0;
};

/// Groups segments by section id.
std::map<std::string, std::vector<PassSegment>> group_by_section(std::vector<PassSegment> segments);

/// Order in which solve_offline solves sections: most distinct vehicles first, then most
/// passes, then network order; so vehicles are calibrated on the best covered sections
/// and reused (anchors or fast path) on the others.
std::vector<std::string> calibration_order(const RoadNetwork& net,
                                           const std::map<std::string, std::vector<PassSegment>>& by_section);

/// Half-car wheelbases are first estimated per vehicle over all its passes
/// (with_vehicle_wheelbase_estimates, wheelbase.h; disagreements go to the warnings).
SolveReport solve_offline(const RoadNetwork& net, const std::vector<Pass>& passes, const PipelineConfig& config,
                          CalibrationBook& book, const SolveProgress& progress = {});

}  // namespace roadfleet
