#pragma once
// Lagged products of two signals, all lags at once.
#include <cstddef>
#include <span>
#include <vector>

namespace roadfleet {

/// c[k + max_lag] = sum_j a[j] b[j + k] for k in [-max_lag, max_lag], terms outside either
/// signal taken as zero. Computed as the inverse FFT of conj(A) B over a zero-padded
/// length >= max(|a|, |b|) + max_lag (no wrap-around): O(n log n) instead of O(n max_lag),
/// equal to the direct sums up to round-off.
std::vector<double> lagged_products(std::span<const double> a, std::span<const double> b, std::size_t max_lag);

}  // namespace roadfleet
