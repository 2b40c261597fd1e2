#pragma once
#include <span>
#include <vector>

namespace roadfleet {

/// Least-squares fit of a polynomial of `degree` over the sample index, subtracted.
/// Degree 2 removes what an unknown initial velocity (linear) and a constant
/// accelerometer bias (quadratic) leave after double integration.
std::vector<double> detrend_polynomial(std::span<const double> x, int degree);
void detrend_polynomial_in_place(std::span<double> x, int degree);

inline constexpr int kMaxDetrendDegree = 8;

}  // namespace roadfleet
