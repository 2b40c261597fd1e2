#include "roadfleet/vehicle/sprung_mass.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace roadfleet {

void validate(const SprungMassParameters& p) {
  if (!std::isfinite(p.m_kg) || p.m_kg <= 0) throw std::invalid_argument("m_kg must be finite and > 0, got " + std::to_string(p.m_kg));
  if (!std::isfinite(p.k_N_per_m) || p.k_N_per_m <= 0)
    throw std::invalid_argument("k_N_per_m must be finite and > 0, got " + std::to_string(p.k_N_per_m));
}

}  // namespace roadfleet
