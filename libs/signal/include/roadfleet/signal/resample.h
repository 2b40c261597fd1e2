#pragma once
#include <span>
#include <vector>

namespace roadfleet {

/// Linear interpolation of (x, y) at x_out; x strictly increasing. Points outside
/// [x.front(), x.back()] get NaN so callers see where a signal has no support.
std::vector<double> interpolate_linear(std::span<const double> x, std::span<const double> y,
                                       std::span<const double> x_out);

/// Uniform grid start + i * spacing, i = 0..count-1.
std::vector<double> uniform_grid(double start, double spacing, std::size_t count);

}  // namespace roadfleet
