#pragma once
// Sprung-mass vehicle (paper Fig. 1a, Eq. 1-2): one body of mass m on a tyre/suspension
// spring k, no damping. Equation of motion
//     m y'' + k (y - r) = 0                                           (Eq. 1-2)
// with y the body displacement and r the road elevation under the wheel.
#include <array>
#include <string_view>

namespace roadfleet {

struct SprungMassParameters {
  double m_kg = 0.0;
  double k_N_per_m = 0.0;

  /// The only group the direct-integration inverse sees: r = y + (m/k) y''.
  double m_over_k_s2() const { return m_kg / k_N_per_m; }
  friend bool operator==(const SprungMassParameters&, const SprungMassParameters&) = default;
};

/// Field names as in the vehicle YAML of docs/formats.md: m_kg, k_N_per_m.
inline constexpr std::array<std::string_view, 2> kSprungMassParameterNames{"m_kg", "k_N_per_m"};

/// Throws std::invalid_argument naming the field unless m and k are finite and > 0.
void validate(const SprungMassParameters& p);

}  // namespace roadfleet
