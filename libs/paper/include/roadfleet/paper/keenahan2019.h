#pragma once
// Every number of Keenahan, Ren & O'Brien (2019) that the code uses, as
// config/paper/keenahan2019.yaml holds it (units SI, axle 1 the front axle). Tests,
// benchmarks and tools/studies read the paper through this one reader; nothing else
// parses that file.
#include <filesystem>
#include <vector>

#include "roadfleet/road/iso8608.h"
#include "roadfleet/vehicle/half_car.h"
#include "roadfleet/vehicle/sprung_mass.h"

namespace roadfleet {

/// first, first + step, ... up to last (inclusive), as the paper's grids are given.
struct PaperRange {
  double first = 0.0;
  double last = 0.0;
  double step = 0.0;
};

struct Keenahan2019 {
  struct Newmark {
    double dt_s = 0.0;   ///< time step = sampling interval (1 kHz)
    double gamma = 0.0;  ///< Eq. 10
    double beta = 0.0;   ///< 0.25 (0.5 + gamma)^2
  } newmark;

  struct Road {
    double length_m = 0.0;
    Iso8608Class iso8608_class = Iso8608Class::A;
    double tyre_patch_moving_average_m = 0.0;
  } road;

  SprungMassParameters figure3_sprung_mass;  ///< Figure 3
  HalfCarParameters table1_half_car;         ///< Table 1

  /// Table 2 (true vehicles, CE initial mean) and Table 3 (the m/k the paper's CE found).
  struct SprungMassFleet {
    SprungMassParameters initial_mean;
    std::vector<SprungMassParameters> vehicles;
    std::vector<double> paper_found_m_over_k_s2;  ///< parallel to vehicles
  } table2;

  /// Figure 7: local fleets of four, (m0 -+ dm, k0 -+ dk), over a grid of (m0, k0).
  struct ObjectiveContours {
    SprungMassParameters truth;
    SprungMassParameters delta;
    PaperRange m0_kg;
    PaperRange k0_N_per_m;
    SprungMassParameters point_a;  ///< same m/k as the truth: the profiles match
    SprungMassParameters point_b;  ///< different m/k: the profiles disagree
  } figure7;

  /// Table 4: the half-car fleet (D1 = D2 = Table 1's for all) and the CE initial values.
  struct HalfCarFleet {
    HalfCarParameters initial_values;
    std::vector<HalfCarParameters> vehicles;
  } table4;

  double cross_entropy_elite_fraction = 0.0;
  double noise_snr_power_ratio = 0.0;  ///< Eq. 34-35, the paper's "1 % noise"
};

/// Reads the paper file. Throws std::runtime_error naming the file, the field (dotted
/// path, e.g. `half_car_fleet_table4.vehicles[2].Ks1`), its line where known, and what
/// was expected, on a missing or malformed field.
Keenahan2019 load_keenahan2019(const std::filesystem::path& path);

}  // namespace roadfleet
