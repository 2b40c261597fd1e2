#pragma once
// Band-limiting of the measured signals before the inverse.
//
// The half-car inverse differentiates what it is given: theta'' from the measured pitch
// rate and each axle's acceleration from its computed displacement, so the profile
// contains up to the second derivative of the pitch rate. White sensor noise spread
// up to the Nyquist frequency is amplified by (2 pi f)^2 there; at 1 kHz and SNR 100
// that buries the profile. Only wavelengths longer than ~0.3 m matter (the tyre patch
// averages shorter ones away, and the band measures start at 0.5 m), and with a noisy
// sensor the shortest of them are not recoverable from one vehicle: measured on the
// exact model at SNR 100 (libs/inverse/tests), the Table 1 half-car's band error is
// 2.4 with a limit at v / 0.3 m, 2.0 at v / 0.5 m, 0.41 at v / 1 m and 0.18 at v / 2 m
// (622 unfiltered). The default keeps wavelengths >= 1 m, below the 1.3 m where IRI's
// sensitivity band starts; noise-free data or a clean sensor can use 0.3 m. A zero-phase (forward-backward) Butterworth low-pass at that
// frequency removes the noise that would be amplified without delaying the signal.
// The inverse is linear and time-invariant, so filtering its inputs is the same as
// filtering its output: inside the band the profile is unchanged.
#include <span>
#include <vector>

namespace roadfleet {

/// Shortest wavelength kept by default (see above).
inline constexpr double kShortestWavelength_m = 1.0;

/// Cut-off (Hz) that keeps every wavelength >= shortest_wavelength_m at speeds up to
/// max_speed_mps: f_c = max_speed / shortest_wavelength.
double band_limit_cutoff_hz(double max_speed_mps, double shortest_wavelength_m = kShortestWavelength_m);

/// Zero-phase Butterworth low-pass of `order` (even) at cutoff_hz. A cut-off at or
/// above 0.45 fs (or <= 0) returns the signal unchanged.
std::vector<double> band_limit(std::span<const double> signal, double dt_s, double cutoff_hz, int order = 4);

}  // namespace roadfleet
