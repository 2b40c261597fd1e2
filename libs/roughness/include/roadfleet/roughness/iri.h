#pragma once
// International Roughness Index by Sayers' quarter-car simulation (ASTM E1926, the
// "Golden Car"; Sayers 1995, "On the calculation of IRI from longitudinal road profile").
//
// Quarter car per unit sprung mass, zs body, zu axle, y road elevation, speed v:
//     zs'' = -k2 (zs - zu) - c (zs' - zu')
//     mu zu'' = k2 (zs - zu) + c (zs' - zu') - k1 (zu - y)
// k1 = 653, k2 = 63.3 (1/s^2), c = 6 (1/s), mu = 0.15, v = 80 km/h. Sayers writes it for
// the derivatives Z = [zs', zs'', zu', zu''] / v driven by the profile slope y' = dy/dx:
//     dZ/dt = A Z + b y',   b = [0, 0, 0, k1/mu]
// With the profile linear between samples the slope is constant over each step, so the
// exact (zero-order-hold) discretisation over a step dx (dt = dx / v) is
//     Z_{i+1} = ST Z_i + PR y'_i,   ST = e^{A dt},  PR = A^-1 (ST - I) b,
// obtained together as exp([[A, b], [0, 0]] dt). The rectified slope sum gives
//     IRI = 1000 / L * sum_i |Z1 - Z3|_{i+1} dx_i   [m/km]
// over the steps of a segment of length L (for uniform dx: ASTM's (1/n) sum |Z1 - Z3|).
// Irregular spacing: each step uses its own dx (ST, PR recomputed; reused while dx does
// not change), which is exact for the piecewise-linear profile, no resampling.
//
// Initial state (ASTM E1926): Z1 = Z3 = (y(x_s + 11 m) - y(x_s)) / 11 m, Z2 = Z4 = 0, at
// the start chainage x_s of the first segment; the state is then carried across
// segments. Samples before x_s are ignored. Segment boundaries x_s + k L that fall
// between samples get a linearly interpolated point (this splits a step without
// changing the piecewise-linear input). Only complete segments are reported.
//
// Smoothing (IriOptions::smoothing, base b = 0.25 m):
//  - Astm (default): ASTM E1926 asks for a moving average of base 250 mm when the sample
//    interval is shorter than 250 mm; at 250 mm and coarser nothing is applied (there
//    is nothing to average: the base would be one sample). Uniform profiles (all
//    intervals within 1e-5 of the median) with dx < b get ASTM's k-point average,
//    k = round(b / dx), centred on each sample (half a sample early for even k; the
//    window shrinks to the largest symmetric one that fits at the ends). Irregular
//    profiles with median interval < b get roadfleet::moving_average (centred box of
//    length b over the piecewise-linear profile). The two differ by < 0.3 % in IRI on
//    uniform class-B profiles at 0.01-0.1 m (k-point vs continuous box).
//  - ReferenceSampleMean: what the Sroubek & Sorel reference code does, for comparison
//    with its published values: if any interval is <= b/2, every sample in order is
//    replaced by the mean of the samples within +-b/2 of it, in place (samples before it
//    already replaced).
//  - None.
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <array>
#include <span>
#include <utility>
#include <vector>

#include "roadfleet/road/road_profile.h"

namespace roadfleet {

/// ASTM E1926 Golden Car, parameters per unit sprung mass.
struct QuarterCar {
  double k1 = 653.0;   ///< tyre stiffness / ms, 1/s^2
  double k2 = 63.3;    ///< suspension stiffness / ms, 1/s^2
  double c = 6.0;      ///< suspension damping / ms, 1/s
  double mu = 0.15;    ///< unsprung / sprung mass
};

inline constexpr double kIriSpeed_mps = 80.0 / 3.6;

enum class IriSmoothing { Astm, ReferenceSampleMean, None };

struct IriOptions {
  QuarterCar car{};
  double speed_mps = kIriSpeed_mps;
  double initial_slope_length_m = 11.0;  ///< ASTM E1926; shortened to the profile if longer
  IriSmoothing smoothing = IriSmoothing::Astm;  ///< see the header comment
  double moving_average_base_m = 0.25;
};

/// Discrete Golden Car over one step: Z_{i+1} = st Z_i + pr * slope_i.
struct QuarterCarStep {
  Eigen::Matrix4d st;
  Eigen::Vector4d pr;
};
/// Exact ST and PR of the header comment for a step of dx_m at options.speed_mps.
QuarterCarStep quarter_car_step(double dx_m, const IriOptions& options = {});

/// The Golden Car driven by the profile slope, one step at a time (the recursion of the
/// header comment); ST and PR are recomputed only when the step length changes.
class GoldenCar {
 public:
  /// ASTM E1926 initial state: Z1 = Z3 = initial_slope, Z2 = Z4 = 0.
  explicit GoldenCar(double initial_slope, const IriOptions& options = {});
  /// Advances over dx_m > 0 with constant slope; returns the suspension rate Z1 - Z3
  /// (m/m: the IRI-filtered slope) at the end of the step.
  double step(double dx_m, double slope);

 private:
  IriOptions options_;
  Eigen::Vector4d z_;
  QuarterCarStep step_{Eigen::Matrix4d::Identity(), Eigen::Vector4d::Zero()};
  double last_dx_m_ = -1.0;
  // The last few steps by their exact dx: chainages of a grid far from 0 give intervals
  // that alternate between a few doubles more than 1e-12 apart, and the matrix exponential
  // was recomputed at nearly every sample (a third of a fast-path section solve, perf).
  // A step found here is the one quarter_car_step computes for that dx: same results.
  static constexpr std::size_t kCachedSteps = 8;
  std::array<std::pair<double, QuarterCarStep>, kCachedSteps> cache_{};
  std::size_t cached_ = 0, next_slot_ = 0;
};

/// The IRI-filtered slope profile: the Golden Car's suspension rate Z1 - Z3 at every
/// sample (0 at the first), after the smoothing of `options` and from the ASTM initial
/// state of the first sample, for samples at strictly increasing chainages. The IRI of
/// the whole profile is the mean of |result| weighted by the intervals, x 1000. Throws as
/// iri_segments on bad input.
std::vector<double> iri_filtered_slope(std::span<const double> chainage_m, std::span<const double> elevation_m,
                                       const IriOptions& options = {});

struct IriSegment {
  double start_m = 0.0;
  double end_m = 0.0;
  double iri_m_per_km = 0.0;
};

/// IRI per consecutive segment of segment_length_m from start_m (NaN: the first sample)
/// for samples at strictly increasing chainages. Throws std::invalid_argument on size
/// mismatch, fewer than 2 samples, non-increasing or non-finite chainage, non-finite
/// elevation, segment_length_m <= 0 or start_m outside [first, last) chainage.
std::vector<IriSegment> iri_segments(std::span<const double> chainage_m, std::span<const double> elevation_m,
                                     double segment_length_m,
                                     double start_m = std::numeric_limits<double>::quiet_NaN(),
                                     const IriOptions& options = {});

/// Same on a uniform profile.
std::vector<IriSegment> iri_segments(const RoadProfile& profile, double segment_length_m,
                                     double start_m = std::numeric_limits<double>::quiet_NaN(),
                                     const IriOptions& options = {});

/// IRI of the whole profile (one segment from the first to the last sample).
double iri_m_per_km(std::span<const double> chainage_m, std::span<const double> elevation_m,
                    const IriOptions& options = {});
double iri_m_per_km(const RoadProfile& profile, const IriOptions& options = {});

}  // namespace roadfleet
