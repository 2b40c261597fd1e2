#pragma once
// Removal of the long-wavelength drift the inverse cannot avoid.
//
// The integration constants are unknown in service (the vehicle is already moving when
// recording starts) and accelerometers have a bias. An error dv in the initial
// velocity adds dv t to the body displacement, a bias b adds b t^2 / 2, an initial
// pitch error adds D_i dtheta to each axle, and low-frequency sensor noise integrates
// to a random walk. All of it lives at wavelengths far longer than the road features
// that matter (IRI responds to 1.3-30 m). The drift is removed in the distance domain:
//   1. least-squares quadratic detrend (the exact form of the bias and velocity terms);
//   2. zero-phase Butterworth high-pass of order 4 (8 after forward-backward) at
//      cutoff_wavelength_m, default 100 m: the gain is 0.9999 at 30 m, 0.996 at 50 m, 0.5 at 100 m.
#include <span>
#include <vector>

namespace roadfleet {

inline constexpr double kDriftCutoffWavelength_m = 100.0;

/// Leading and trailing NaN (no support, settling) are kept as NaN; the finite run
/// between them must have no gaps.

std::vector<double> remove_drift(std::span<const double> profile_m, double spacing_m,
                                 double cutoff_wavelength_m = kDriftCutoffWavelength_m);

/// remove_drift of each profile, bit for bit, with the high-pass run on several profiles
/// at once (filtfilt_each): the IRI bootstrap's replicates.
std::vector<std::vector<double>> remove_drift_each(std::span<const std::vector<double>> profiles_m, double spacing_m,
                                                   double cutoff_wavelength_m = kDriftCutoffWavelength_m);

}  // namespace roadfleet
