#pragma once
// A half-car's wheelbase checked against the road the rest of the fleet measured.
//
// A pass's own estimate (wheelbase_estimate.h) correlates its rear-axle profile with its
// own front-axle profile; both come from one inverse with the fleet's nominal vehicle,
// whose errors mix the axles alike, and on a vehicle far from the nominal that
// correlation can peak at a false lag (campaign matrix 341-370, S358: 53 % and 112 % too
// long). The road, though, is common to the fleet. In a section, with the passes'
// front-axle profiles registered to each other (section_alignment.h; the GPS error of a
// pass is common to its two axles), the rear-axle profile of a pass placed with the
// wheelbase L' is the road shifted by L' - L along the direction of travel:
//     rear(x) = r(x + d (L' - L)),   d = +1 driving towards higher chainage, -1 else,
// so its lag against the mean front profile of the other vehicles' passes gives the
// correction c = L - L' (alignment.h's offset o: c = d o). The reference carries neither
// the pass's noise nor its vehicle's axle mixing. Slopes in [min_wavelength_m,
// max_wavelength_m] are correlated, as in the pass estimate; L' + c is searched in
// [min_wheelbase_m, max_wheelbase_m].
//
// Each pass's GPS offset comes from registering the section's front-axle profiles
// (align_section); its rear axle shares it. Per vehicle, the wheelbases of its passes
// over every section where another vehicle's passes give a reference are combined by
// their median, trusted when most of them agree. Where they do not (the vehicle's inverse
// at L' far from its road: lever arms off by metres, S358's 112 %), its passes are
// inverted and placed again at the nominal vehicle's wheelbase and measured from there.
// A correction is measured once more at the corrected placement and put back unless that
// confirms it (confirm_correction): a road feature can repeat at another lag.
//
// Measured (campaign matrix, used vs true wheelbase; docs/decisions.md D37): 598 half-cars
// of seeds 311-370, |error| worst 111.6 -> 14.4 %, beyond 10 %: 14 -> 5; untouched 401-430
// (304) worst 14.4 -> 10.0 %, p90 5.0 -> 4.8 %. The measurement's own bias on a vehicle far
// from the nominal is a few per cent (the nominal inverse's phase differs between the axles).
#include <cstddef>
#include <limits>
#include <map>
#include <span>
#include <set>
#include <string>
#include <vector>

#include "roadfleet/geo/road_network.h"
#include "roadfleet/pipeline/pass_segment.h"
#include "roadfleet/pipeline/pipeline_config.h"

namespace roadfleet {

struct FleetWheelbaseCorrection {
  std::string vehicle_id;
  double wheelbase_m = std::numeric_limits<double>::quiet_NaN();  ///< L' the segments were cut with
  /// The wheelbase its passes were inverted and placed with for the lags: L', or the
  /// nominal vehicle's when the lags at L' did not agree.
  double measured_at_m = std::numeric_limits<double>::quiet_NaN();
  /// Median of the passes' measured wheelbases, minus L'.
  double correction_m = std::numeric_limits<double>::quiet_NaN();
  double spread_m = std::numeric_limits<double>::quiet_NaN();     ///< 1.4826 x MAD of those (0 with one)
  double median_correlation = 0.0;
  std::size_t lags_used = 0, lags_tried = 0;
  /// Valid lags within max(fleet_agreement_m, |median - measured_at_m| / 4) of the median.
  std::size_t lags_agreeing = 0;
  /// At least two lags, and more than half of them, agree: one lag of a featureless or
  /// noisy section can peak anywhere in the 1.5-12 m search.
  bool valid() const { return lags_agreeing >= 2 && 2 * lags_agreeing > lags_used; }
};

/// One pass's wheelbase as the fleet's road shows it (NaN: no valid lag).
struct MeasuredWheelbase {
  std::string vehicle_id;
  double wheelbase_m = std::numeric_limits<double>::quiet_NaN();
  double correlation = 0.0;
};

/// In one section: every half-car pass of the vehicles in `placement` (vehicle -> the
/// wheelbase its passes are inverted and placed with for this) measured against the
/// section's other vehicles' passes (at their segments' wheelbases). Empty unless at least
/// two vehicles' half-car passes are there and one of them is in `placement` (else nothing
/// is inverted).
std::vector<MeasuredWheelbase> measure_wheelbases_in_section(const Section& section,
                                                             std::span<const PassSegment> segments,
                                                             const std::map<std::string, double>& placement,
                                                             const PipelineConfig& config);

/// One vehicle's measurements (measured at measured_at_m) combined, relative to the
/// wheelbase wheelbase_m it is placed with.
FleetWheelbaseCorrection combine_wheelbase_measurements(const std::string& vehicle_id, double wheelbase_m,
                                                        double measured_at_m,
                                                        std::span<const MeasuredWheelbase> measurements,
                                                        const WheelbaseEstimateOptions& options);

/// Whether the correction is to be applied: valid and larger than
/// options.fleet_min_correction x wheelbase_m.
bool applies(const FleetWheelbaseCorrection& correction, const WheelbaseEstimateOptions& options);

/// Per half-car vehicle of `by_section` (in order of first appearance), its wheelbase
/// correction from the sections it shares with other vehicles (measured at its segments'
/// wheelbase, again at the nominal one where those lags disagree). Each segment is
/// inverted with config.consensus.half_car_initial at the wheelbase measured at (lever
/// fraction and dynamic index kept: nominal_half_car_at, wheelbase_estimate.h).
/// With `only`, just those vehicles are measured (the others still give the reference).
std::vector<FleetWheelbaseCorrection> fleet_wheelbase_corrections(
    const RoadNetwork& net, const std::map<std::string, std::vector<PassSegment>>& by_section,
    const PipelineConfig& config, const std::set<std::string>* only = nullptr);

/// After a correction from before_m to the placement `next` was measured at, the next
/// measurement confirms it when valid and within options.fleet_confirm_tolerance of the
/// placement (and refines it by `next` when that applies); otherwise the wheelbase goes
/// back to before_m. A measurement can peak on a road feature that repeats at another lag
/// (held-out 371-400: S371's veh-03 4.26 -> 4.00 -> 2.02 m, true 4.51), which the
/// measurement at the corrected placement does not confirm.
struct ConfirmedWheelbase {
  bool confirmed = false;
  double wheelbase_m = 0.0;
};
ConfirmedWheelbase confirm_correction(const FleetWheelbaseCorrection& next, double before_m,
                                      const WheelbaseEstimateOptions& options);

/// Corrections awaiting their confirmation: vehicle -> the wheelbase before.
using PendingWheelbaseCorrections = std::map<std::string, double>;

/// The check as solve_offline runs it, in two calls. With `pending` empty: every vehicle
/// whose segments' wheelbase is not given (PassSegment::wheelbase_given: estimated or the
/// default) and whose correction applies gets config.estimated_wheelbase_m = L' + c and
/// goes into *pending. With `pending` set (the passes cut again at the corrections): each
/// pending vehicle is confirmed or put back (confirm_correction). Returns the vehicles
/// whose wheelbase changed (their passes are to be cut again). A given wheelbase is kept;
/// one the fleet disagrees with by more than wheelbase_estimate.disagreement is reported.
/// Each change is appended to *warnings.
std::set<std::string> correct_wheelbases_by_fleet(const RoadNetwork& net,
                                                  const std::map<std::string, std::vector<PassSegment>>& by_section,
                                                  PipelineConfig& config, PendingWheelbaseCorrections& pending,
                                                  std::vector<std::string>* warnings);

}  // namespace roadfleet
