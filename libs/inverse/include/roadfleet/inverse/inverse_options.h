#pragma once
#include <span>

#include "roadfleet/vehicle/newmark.h"

namespace roadfleet {

struct InverseOptions {
  /// Newmark constants of the inverse (Eq. 10). The paper's gamma = 0.8 is first-order
  /// accurate: on continuous-time data it differentiates with a phase lead of about
  /// (gamma - 1/2) omega dt, which the half-car's axle terms amplify. Measured against
  /// the exact model (libs/inverse/tests, Table 1 half-car, noise-free, moving start):
  /// band error 2.4 % and IRI error 2.0 % with gamma 0.8, 1.4 % and 0.7 % with 0.6,
  /// 1.2 % and 0.3 % with 0.55. The default 0.6 keeps fast forgetting of the unknown
  /// start (error x -(1-gamma)/gamma = -0.67 per step) and a moderate Nyquist gain;
  /// use NewmarkConstants{} (the paper's) to invert data from the paper's own forward
  /// model exactly.
  NewmarkConstants newmark = NewmarkConstants::with_gamma(0.6);
  /// Zero-phase low-pass of the measured signals before the inverse (band_limit.h);
  /// 0 disables it (noise-free round-off checks).
  double band_limit_cutoff_hz = 0.0;
  int band_limit_order = 4;
  /// Least-squares detrend of the integrated body motion over the pass, in time: body
  /// displacement (quadratic: bias b gives b t^2/2, a velocity error dv gives dv t),
  /// body velocity and pitch angle (linear). The vehicle's true mean motion over a pass
  /// is level, so this removes the unknown integration constants and sensor bias where
  /// they are polynomial, in time, before speed variations bend them in distance. Off
  /// for the exact round-off check, where the initial state is known.
  bool detrend_body_motion = true;
  /// The unknown initial state of the inverse (theta'' and the axle states at the first
  /// sample) causes a transient that decays with -(1-gamma)/gamma per step and with the
  /// suspension time constant Cs/Ks: profiles are NaN for this long from the start so no
  /// later step (detrend, filters, consensus) sees it. 0 keeps every sample.
  double settle_time_s = 0.3;
};

/// Number of leading samples covered by options.settle_time_s at interval dt_s.
std::size_t settling_samples(const InverseOptions& options, double dt_s);
/// Sets those leading samples of a profile to NaN.
void mark_settling(const InverseOptions& options, double dt_s, std::span<double> profile_m);

}  // namespace roadfleet
