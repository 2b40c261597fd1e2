#pragma once
// Butterworth IIR filters as cascades of second-order sections, and zero-phase
// (forward-backward) application. Used to band-limit measured signals before the
// inverse differentiates them, and to remove long-wavelength drift from profiles.
#include <span>
#include <vector>

namespace roadfleet {

/// One second-order section: y[n] = b0 x[n] + b1 x[n-1] + b2 x[n-2] - a1 y[n-1] - a2 y[n-2].
struct Biquad {
  double b0, b1, b2, a1, a2;
};

/// Digital Butterworth low-pass of even `order` (2, 4, 6, 8) by the bilinear transform
/// with pre-warped cut-off. |H(f_c)| = 1/sqrt(2) for one pass.
std::vector<Biquad> butterworth_lowpass(int order, double cutoff_hz, double sample_rate_hz);

/// Digital Butterworth high-pass, same conventions.
std::vector<Biquad> butterworth_highpass(int order, double cutoff_hz, double sample_rate_hz);

/// Causal filtering through all sections, zero initial state.
std::vector<double> filter(std::span<const Biquad> sections, std::span<const double> x);

/// Zero-phase filtering (forward then backward). The magnitude response is |H|^2, so the
/// -3 dB point of a single pass becomes -6 dB. Ends are padded by odd reflection over
/// 3 x the slowest time constant (at most the signal length) to suppress start-up transients.
std::vector<double> filtfilt(std::span<const Biquad> sections, std::span<const double> x);

/// filtfilt of each signal, bit for bit, computed several signals at a time: one signal's
/// recursion waits on its previous output, so independent signals in lockstep overlap
/// (the IRI bootstrap's drift removal of its replicates). Signals of any lengths.
std::vector<std::vector<double>> filtfilt_each(std::span<const Biquad> sections,
                                               std::span<const std::vector<double>> signals);

}  // namespace roadfleet
