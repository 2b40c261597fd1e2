#pragma once
// Fixed-interval smoothing of a slowly wandering offset seen through white noise: the
// Rauch-Tung-Striebel smoother of the scalar random walk
//     x_k = x_{k-1} + w_k,   w_k ~ N(0, step_variance[k])      (k >= 1)
//     y_k = x_k + v_k,       v_k ~ N(0, measurement_variance)
// with a diffuse prior on x_0. The result minimises
//     sum_k (y_k - x_k)^2 / measurement_variance + sum_{k>=1} (x_k - x_{k-1})^2 / step_variance[k],
// so with every step_variance 0 it is the mean of y (a constant offset), and as
// measurement_variance -> 0 it follows y.
//
// Map matching uses it for the chainage error that integrating noisy GNSS speeds leaves
// (a random walk) against the GNSS positions (metres of white error).
#include <span>
#include <vector>

namespace roadfleet {

/// E[x_k | y_0 .. y_{n-1}] for every k. step_variance has y's size (entry 0 unused);
/// throws std::invalid_argument on a size mismatch, a negative variance or an empty y.
std::vector<double> smooth_random_walk(std::span<const double> y, std::span<const double> step_variance,
                                       double measurement_variance);

}  // namespace roadfleet
