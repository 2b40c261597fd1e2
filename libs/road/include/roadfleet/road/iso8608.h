#pragma once
// ISO 8608 random road profiles (the road of the paper is class A, 100 m long).
//
// Displacement PSD, one-sided, in m^3 (m^2 per cycle/m):
//     Gd(n) = Gd(n0) (n / n0)^-w,   n0 = 0.1 cycles/m, w = 2,
// with Gd(n0) of class i (A = 0 ... H = 7) at the geometric mean 16e-6 * 4^i m^3 and
// class limits 8e-6 * 4^i .. 32e-6 * 4^i (a factor 2 either side of the mean). ISO 8608
// gives class A no lower and class H no upper limit; iso8608_class_from_gd follows that.
#include <cstdint>
#include <string>
#include <string_view>

#include "roadfleet/road/road_profile.h"

namespace roadfleet {

enum class Iso8608Class { A = 0, B, C, D, E, F, G, H };

inline constexpr double kIso8608N0_cycles_per_m = 0.1;
inline constexpr double kIso8608Waviness = 2.0;
inline constexpr int kIso8608ClassCount = 8;

/// Geometric-mean Gd(n0) of the class: 16e-6 * 4^i m^3.
double iso8608_gd_n0_m3(Iso8608Class c);

struct Iso8608Bounds {
  double lower_m3;  ///< 8e-6 * 4^i (class A: treated as 0 when classifying)
  double upper_m3;  ///< 32e-6 * 4^i (class H: treated as infinite when classifying)
};
Iso8608Bounds iso8608_bounds_m3(Iso8608Class c);

/// The class whose limits contain gd_n0_m3 (a value on a limit goes to the smoother
/// class: [lower, upper] is closed at the top). Below 32e-6 is A, above 131072e-6 is H.
/// Throws std::invalid_argument if gd_n0_m3 is not finite and > 0.
Iso8608Class iso8608_class_from_gd(double gd_n0_m3);

/// Gd(n) = gd_n0_m3 (n / n0)^-waviness.
double iso8608_gd_m3(double gd_n0_m3, double n_cycles_per_m, double waviness = kIso8608Waviness);

/// "A" .. "H".
std::string to_string(Iso8608Class c);
char to_char(Iso8608Class c);
/// Accepts one letter A..H, either case, surrounding blanks ignored; throws
/// std::invalid_argument quoting the text otherwise.
Iso8608Class parse_iso8608_class(std::string_view text);

struct Iso8608Options {
  double start_m = 0.0;
  /// Spatial frequency band of the generated profile, cycles/m. max <= 0 means the
  /// Nyquist frequency 1 / (2 spacing). Components are on a grid of
  /// dn = 1 / (N spacing), N = power of two >= 2 x samples (so the realisation is not
  /// periodic over the profile), and only those inside [min, max] are non-zero.
  double min_frequency_cycles_per_m = 0.01;
  double max_frequency_cycles_per_m = 0.0;
  double waviness = kIso8608Waviness;
  /// If > 0, overrides the class's geometric-mean Gd(n0) (any roughness level).
  double gd_n0_m3 = 0.0;
};

/// Random profile of `length_m` (samples at start, start + spacing, ..., count
/// floor(length/spacing) + 1) by the sum of cosines
///     z(x) = sum_k sqrt(2 Gd(n_k) dn) cos(2 pi n_k (x - start) + phi_k),
/// evaluated with one inverse FFT; deterministic amplitudes, phases phi_k uniform in
/// [0, 2 pi) from std::mt19937_64(seed) (53-bit mantissa from each draw, so the result
/// is the same with any standard library). Expected one-sided PSD = Gd(n) in the band,
/// variance = sum Gd(n_k) dn, mean zero. Throws std::invalid_argument on length <= 0,
/// spacing <= 0 or an empty band.
RoadProfile generate_iso8608_profile(Iso8608Class c, double length_m, double spacing_m, std::uint64_t seed,
                                     const Iso8608Options& options = {});

}  // namespace roadfleet
