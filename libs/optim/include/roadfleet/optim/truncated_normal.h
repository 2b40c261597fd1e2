#pragma once
// Exact sampling of a normal distribution truncated to [lower, upper], used by the
// Cross-Entropy optimiser so that no trial outside the bounds is ever drawn (better than
// clipping, which piles probability mass onto the bounds).
#include <cstdint>
#include <random>

namespace roadfleet {

/// Draws from N(mean, std^2) conditioned on lower <= x <= upper (bounds may be infinite).
/// Method, on the standardised interval [a, b] = [(lower - mean)/std, (upper - mean)/std]:
///  - a <= 0 <= b and b - a >= 1.5: plain normal draws rejected until inside
///    (acceptance >= 0.43);
///  - a <= 0 <= b, narrower: uniform proposal on [a, b] accepted with exp(-z^2/2)
///    (acceptance >= 0.75);
///  - a > 0 (b < 0 by symmetry): Robert (1995) — if b - a <= 1/lambda a uniform
///    proposal accepted with exp((a^2 - z^2)/2), else the translated exponential
///    proposal z = a + Exp(lambda), lambda = (a + sqrt(a^2 + 4))/2, accepted with
///    exp(-(z - lambda)^2/2) and z <= b (acceptance >= ~0.48).
/// So every case costs a bounded expected number of draws however far in the tail the
/// interval lies. std == 0 returns mean clamped to the bounds. The result is clamped to
/// [lower, upper] against rounding, so it is always inside. Deterministic for a seed.
class TruncatedNormalSampler {
 public:
  explicit TruncatedNormalSampler(std::uint64_t seed) : rng_(seed) {}

  /// Throws std::invalid_argument if lower > upper, std < 0 or an argument is NaN.
  double operator()(double mean, double std, double lower, double upper);

  /// Unbounded N(0, 1) draw from the same stream.
  double standard_normal() { return normal_(rng_); }
  /// Uniform on [0, 1) with 53 random bits.
  double uniform01() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }

 private:
  double standard_truncated(double a, double b);
  double right_tail(double a, double b);  // 0 < a < b

  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
};

}  // namespace roadfleet
