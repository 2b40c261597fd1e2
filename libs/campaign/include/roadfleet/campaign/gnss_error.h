#pragma once
// GNSS position error of one coordinate at the fix times (docs/accuracy.md: a real
// receiver's error is not white but a first-order Gauss-Markov process, sigma 1-5 m,
// correlation time 10-60 s, at 1-10 Hz).
//
// Gauss-Markov (exponentially correlated) with standard deviation sigma and correlation
// time tau, sampled every dt, by its exact discretisation:
//     e_0 ~ N(0, sigma^2),   e_{k+1} = phi e_k + sigma sqrt(1 - phi^2) w_k,   phi = exp(-dt / tau),
// w_k ~ N(0, 1); stationary, E[e_k e_{k+m}] = sigma^2 phi^m = sigma^2 exp(-m dt / tau), so
// the correlation at lag tau is e^-1. White error is the limit tau -> 0 (phi = 0).
#include <cstddef>
#include <random>
#include <vector>

namespace roadfleet {

enum class GnssErrorKind { white, gauss_markov };

/// n samples at interval dt_s of a stationary Gauss-Markov process (white if
/// kind == white or tau_s <= 0). Throws std::invalid_argument on sigma < 0 or dt <= 0.
std::vector<double> gnss_error_series(std::size_t n, GnssErrorKind kind, double sigma_m, double tau_s, double dt_s,
                                      std::mt19937_64& rng);

}  // namespace roadfleet
