#pragma once
// The half-car's wheelbase L = D1 + D2 estimated from its own pass.
//
// The rear axle rolls over the road the front axle rolled over one wheelbase earlier:
// in the front axle's travelled distance d, r2(d) = r1(d - L) (same wheel path). The
// pass is inverted with the fleet's nominal vehicle (invert_half_car, Eq. 17-31; band
// limit at v_max / shortest_wavelength_m as in the pipeline) and both axle profiles are
// put on a grid of d (speed integral or map-matched chainage: an error common to both
// axles cancels; only a local speed-scale error s biases L by s L). Each is
// differentiated on the grid (the slope whitens the road's n^-2 spectrum, so the
// correlation peak is about one shortest wavelength wide instead of one longest) and
// band-passed to [min_wavelength_m, max_wavelength_m] (2-15 m), where the inverse is
// reliable (below: noise amplified by the differentiations; above: drift, detrend). L is the lag
// that maximises the normalised cross-correlation
//     c(s) = sum_j a(x_j) b(x_j + s) / sqrt(sum a^2 sum b^2),   a = P r1', b = P r2',
// over s in [min_wheelbase_m, max_wheelbase_m], refined by a parabola through the peak
// and its neighbours (pipeline/alignment.h does the correlation).
//
// The inverse needs the lever arms itself: with a wrong L' = L + dL the attachment
// points z_i = ys +- D_i theta mix front and rear by about dL / L, which adds
// correlation peaks at lags 0 and -L (not at +L) and a small bias through their tails;
// so the estimate is iterated, re-inverting with D1 = f L_k, D2 = (1 - f) L_k (f = D1/L
// of the nominal vehicle) and Is scaled by (L_k / L_0)^2 (the nominal's dynamic index
// Is / (ms D1 D2) kept: a longer body has a larger pitch inertia). Errors of the other
// parameters also mix the axles, through the force split of Eq. 23-24; the part of that
// mixing at lag 0 is projected out of the rear record before the search, the rest, a
// filter spread over the body's response, biases L by a few centimetres per vehicle
// (measured with +-15 % parameter errors: up to 3 % at L = 2.5 m, 1.7 % at 4.75 m;
// noise-free with the true parameters < 0.3 %).
//
// Quality: the peak correlation over the whole pass, and the spread (1.4826 x median
// absolute deviation) of the estimates over windows of window_m along the pass.
// Fleet-wide, the median over a vehicle's passes (estimate_vehicle_wheelbases) is the
// better figure: one pass can lock onto a wrong peak on a featureless stretch.
//
// Measured on the exact state-space model (libs/pipeline/tests/wheelbase_estimate_test.cpp):
// see the figures there.
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "roadfleet/inverse/band_limit.h"
#include "roadfleet/passfile/pass.h"
#include "roadfleet/vehicle/half_car.h"
#include "roadfleet/vehicle/reference_vehicles.h"

namespace roadfleet {

struct WheelbaseEstimateOptions {
  /// Estimate a half-car's wheelbase from its passes when nothing else gives it, and
  /// check a given one against it (pipeline/wheelbase.h). false: neither.
  bool enabled = true;
  double min_wheelbase_m = 1.5;   ///< lag search range
  double max_wheelbase_m = 12.0;
  /// Band of the correlated slope profiles: from 2 m (at 1 m the noise the inverse
  /// amplifies halves the peak correlation at SNR 100 and buries it at SNR 10).
  double min_wavelength_m = 2.0;
  double max_wavelength_m = 15.0;
  double grid_spacing_m = 0.05;
  /// Band limit of the signals before the inverse: max speed / this (band_limit.h).
  double shortest_wavelength_m = kShortestWavelength_m;
  int iterations = 3;             ///< inverse re-run at the latest estimate (>= 1)
  double window_m = 100.0;        ///< windows for the spread (half-overlapping)
  /// A pass estimate counts only with a whole-pass peak correlation at least this.
  double min_correlation = 0.3;
  /// ... and from at least this much travelled distance.
  double min_distance_m = 60.0;
  /// A given wheelbase differing from the estimate by more than this (relative) is
  /// reported (segment_pass / solve_offline warnings).
  double disagreement = 0.05;
  /// Estimated wheelbases checked against the fleet (fleet_wheelbase.h): a correction
  /// that is valid and exceeds fleet_min_correction of the wheelbase is applied, then
  /// measured again at the corrected placement and kept only when that second measurement
  /// agrees to within fleet_confirm_tolerance (else the wheelbase goes back).
  bool fleet_check = true;
  double fleet_min_correction = 0.01;
  double fleet_confirm_tolerance = 0.05;
  /// The fleet-solver (which checks a vehicle as its sections are solved, not before)
  /// solves the sections it solved with the old wheelbase again only for a correction
  /// larger than this fraction; a smaller one places later solves and passes.
  double fleet_resolve_correction = 0.05;
  /// Lags within this of their median agree (FleetWheelbaseCorrection::valid).
  double fleet_agreement_m = 0.25;
};

struct WheelbaseEstimate {
  double wheelbase_m = std::numeric_limits<double>::quiet_NaN();
  double correlation = 0.0;  ///< whole-pass normalised peak correlation
  /// 1.4826 x MAD of the window estimates (NaN with fewer than 3 windows).
  double window_spread_m = std::numeric_limits<double>::quiet_NaN();
  std::size_t windows = 0;   ///< windows whose peak was interior
  bool valid = false;        ///< interior peak, correlation >= min_correlation, long enough
  std::string reason;        ///< why not valid
};

/// The nominal vehicle at wheelbase L: D1 = f L, D2 = (1 - f) L with the nominal's lever
/// fraction f, Is scaled by (L / L0)^2 (its dynamic index Is / (ms D1 D2) kept).
HalfCarParameters nominal_half_car_at(const HalfCarParameters& nominal, double wheelbase_m);

/// From the measured signals: accel and pitch rate at interval dt_s, and the front axle's
/// travelled distance per sample (non-decreasing; repeated values, a stop, are skipped).
/// `nominal` gives every parameter but the wheelbase, which starts at its D1 + D2.
WheelbaseEstimate estimate_wheelbase(std::span<const double> accel_mps2, std::span<const double> pitch_rate_radps,
                                     double dt_s, std::span<const double> distance_m,
                                     const HalfCarParameters& nominal = kTable1HalfCar,
                                     const WheelbaseEstimateOptions& options = {});

/// A half-car pass, distance from its fix speeds (passfile/pass_kinematics.h). A
/// sprung-mass pass or one without fixes gives an invalid estimate (reason says why).
WheelbaseEstimate estimate_pass_wheelbase(const Pass& pass, const HalfCarParameters& nominal = kTable1HalfCar,
                                          const WheelbaseEstimateOptions& options = {});

/// One vehicle's wheelbase from all its half-car passes: the median of the valid pass
/// estimates.
struct VehicleWheelbaseEstimate {
  std::string vehicle_id;
  double wheelbase_m = std::numeric_limits<double>::quiet_NaN();  ///< NaN: no valid pass
  /// 1.4826 x MAD over the valid passes (0 with one, NaN with none).
  double pass_spread_m = std::numeric_limits<double>::quiet_NaN();
  double median_correlation = 0.0;
  std::size_t passes_used = 0, passes_tried = 0;
  bool valid() const { return passes_used > 0; }
};

/// Per vehicle (by id, in order of first appearance) over its half-car passes;
/// sprung-mass vehicles are left out.
std::vector<VehicleWheelbaseEstimate> estimate_vehicle_wheelbases(std::span<const Pass> passes,
                                                                  const HalfCarParameters& nominal = kTable1HalfCar,
                                                                  const WheelbaseEstimateOptions& options = {});

}  // namespace roadfleet
