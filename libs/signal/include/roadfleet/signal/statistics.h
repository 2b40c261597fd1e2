#pragma once
#include <span>

namespace roadfleet {

double mean(std::span<const double> x);
/// Root mean square about zero.
double rms(std::span<const double> x);
/// Population variance about the mean.
double variance(std::span<const double> x);
/// Median (mean of the two middle values for an even count); NaN if empty.
double median(std::span<const double> x);
/// 1.4826 x the median absolute deviation from the median: the standard deviation of
/// normal data, robust to outliers; NaN if empty.
double robust_sigma(std::span<const double> x);
/// Pearson correlation coefficient; 0 if either signal is constant.
double correlation(std::span<const double> a, std::span<const double> b);

}  // namespace roadfleet
