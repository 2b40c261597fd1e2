#pragma once
// Fleet consensus solve: the vehicle parameters that make every profile agree
// (Keenahan et al. 2019, Sec. 3, Eq. 32-33), paper-faithful and improved, side by side.
//
// PaperCrossEntropy — all parameters of all vehicles in one Cross-Entropy search, as in
//   the paper: sprung mass (m, k) per vehicle; half-car the 12 parameters of Table 4 per
//   vehicle (ms, Is, mu1, mu2, Ks1, Ks2, Cs1, Cs2, Kt1, Kt2, D1, D2; D1 + D2 enters
//   the inverse, the rear axle is placed with the measured wheelbase). Elite 10 %,
//   injection (cross_entropy.h). The objective is FleetObjective's J.
//
// Improved:
//   sprung mass — r_v = x_v + c_v a_v is linear in c_v = m_v / k_v, and so is the
//     per-profile detrend, so S(c) = sum_p || Pi (x_p + c_v(p) a_p) - mean ||^2 is a convex
//     quadratic: its minimiser is the linear least-squares solution (column-pivoting QR
//     of the (P G) x V design). Gauge: none needed — a direction of zero curvature needs
//     c_v Pi a_v equal for every vehicle, i.e. proportional body accelerations on the
//     grid, which different vehicles do not produce; rank is checked and reported.
//     Anchored vehicles (known m/k) move to the right-hand side. J = 0 at the exact
//     solution for noise-free data, so the minimisers of S and of J coincide there.
//   half-car — each vehicle's profiles are invariant to the common scale of its masses,
//     inertia, stiffnesses and dampings (exact), so only 10 groups per vehicle are
//     searched: ln(Is/ms), ln(mu1/ms), ln(mu2/ms), ln(Ks1/ms), ln(Ks2/ms), ln(Cs1/ms),
//     ln(Cs2/ms), ln(Kt1/ms), ln(Kt2/ms) and D1 / L with L the measured wheelbase
//     (D2 = L - D1); ms is held at reference_ms_kg (the scale is reported, not found).
//     An optional short CE stage, then a local refine: Levenberg-Marquardt on the spread
//     residuals (Jacobian by forward differences, one vehicle at a time, normal
//     equations assembled from per-vehicle blocks — the fleet-mean coupling is rank
//     V, see consensus.cpp) or Nelder-Mead on J. Anchored vehicles are held fixed.
//     The LM pays for a vehicle outside the ranges of road vehicles (plausibility_weight,
//     vehicle/plausible_half_car.h): J cannot see parameters that change every vehicle's
//     profile alike, and on mixed fleets the search found such sets far from any vehicle.
//     With search_vehicle_shift the LM also moves each free vehicle's profiles along the
//     road by a shift s_v (both axles, every pass of the vehicle: r(x) -> r(x + s_v)).
//     Why: the passes are registered to each other (pipeline/section_alignment.h) with
//     the parameters known before the search, and a vehicle's parameter error shifts the
//     phase of its profiles; the registration takes that as an offset, common to the
//     vehicle's passes (measured on a campaign with perfect GNSS: cars -7 to -16 cm,
//     trucks +4 to +12 cm with the nominal vehicle). With the offsets frozen, the true
//     parameters no longer make the profiles agree (J at the truth 0.0028, at the
//     search's minimum 0.0015, noise-free) and the minimum lies where the short
//     wavelengths are damped: IRI 6-9 % low on mixed fleets. Searching s_v with the
//     parameters gives the registration back the freedom the frozen offsets took away.
//     A common shift of all vehicles changes nothing but the datum, so the mean shift is
//     held at 0 when no vehicle is anchored. Profiles are shifted by cubic (Catmull-Rom)
//     interpolation on the grid, the grid's ends held constant.
#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "roadfleet/consensus/fleet_data.h"
#include "roadfleet/consensus/fleet_objective.h"
#include "roadfleet/optim/cross_entropy.h"
#include "roadfleet/optim/nelder_mead.h"
#include "roadfleet/vehicle/half_car.h"
#include "roadfleet/vehicle/plausible_half_car.h"
#include "roadfleet/vehicle/sprung_mass.h"

namespace roadfleet {

enum class ConsensusMode { PaperCrossEntropy, Improved };
enum class HalfCarRefine { None, LevenbergMarquardt, NelderMead };

/// Number of searched groups per half-car vehicle in the improved mode.
inline constexpr int kHalfCarGroupCount = 10;

struct ConsensusOptions {
  ConsensusMode mode = ConsensusMode::Improved;
  FleetObjectiveOptions objective{};

  /// CE settings (population, elite_fraction, smoothing, generations, tolerances,
  /// injections, seed). initial_mean/std and bounds are set by the solver from the
  /// fields below.
  CrossEntropyOptions cross_entropy{};
  /// Called once per CE generation of every CE stage (generation, best objective, std);
  /// return false to stop that stage.
  CrossEntropyCallback progress{};

  // --- paper-faithful sprung mass: sampling distribution per vehicle (the paper gives
  // the initial mean, Table 2 text; the std and bounds are this implementation's).
  SprungMassParameters sprung_initial{10000, 3.0e5};
  SprungMassParameters sprung_initial_std{5000, 3.0e6};
  SprungMassParameters sprung_lower{1000, 1.0e5}, sprung_upper{50000, 1.0e7};

  // --- half-car: initial values (Table 4), used by both modes.
  HalfCarParameters half_car_initial{8000, 80000, 300, 800, 3.0e5, 8.0e5, 9000, 10000, 1.0e6, 2.0e6, 2.0, 2.0};
  /// Paper mode: std = relative_std x initial value, bounds [lower, upper] x initial
  /// value (lever arms: [0.25, 1.75] x initial).
  double half_car_relative_std = 1.0;
  double half_car_lower_factor = 0.1, half_car_upper_factor = 5.0;

  // --- improved half-car.
  /// Scale held fixed (the unidentifiable one); 0 means half_car_initial.ms_kg.
  double reference_ms_kg = 0.0;
  /// CE stage before the refine (0 generations: none, start from half_car_initial).
  int improved_ce_generations = 0;
  int improved_ce_population = 100;
  double improved_log_std = 0.5;      ///< CE std of the log groups
  double improved_log_halfwidth = 2.3; ///< bounds: initial ln(group) +- this (factor 10)
  /// Starts for the search that do not assume the fleet is of one kind: before the CE /
  /// refine, each free vehicle in turn takes the template (scale-free groups and D1 / L
  /// of each, the measured wheelbase kept) that gives the lowest J with the others at
  /// their current start; one sweep. Empty: every vehicle starts at half_car_initial.
  std::vector<HalfCarParameters> half_car_start_templates;
  /// Per-vehicle start of the search (indexed like FleetData::vehicle_ids; nullopt or
  /// absent: half_car_initial and the templates). Used by the band continuation.
  std::vector<std::optional<HalfCarParameters>> half_car_start;
  /// LM only: a second start per vehicle (indexed like FleetData::vehicle_ids; nullopt or
  /// absent: the first start's), e.g. an earlier section's estimate of the vehicle. With
  /// any set for a free vehicle the LM runs from both starts and keeps the lower cost
  /// (ConsensusResult::alternative_start_kept).
  std::vector<std::optional<HalfCarParameters>> half_car_alternative_start;
  /// LM only: after the search (both starts), each free vehicle's wheel groups (mu1, mu2,
  /// Kt1, Kt2 over ms) go back to the first start, its body groups and shift stay as found,
  /// and the LM runs again from there; the end of lower cost is kept
  /// (ConsensusResult::wheel_restart_kept). Why: the wheels are seen only through the
  /// short band, and a search started with the body wrong moves them to make up for it,
  /// into a valley where every profile is amplified alike (docs/decisions.md D40).
  bool half_car_wheel_restart = false;
  HalfCarRefine refine = HalfCarRefine::LevenbergMarquardt;
  /// LM only: search a shift along the road per free vehicle with its parameters (see above).
  bool search_vehicle_shift = true;
  double max_vehicle_shift_m = 0.5;   ///< |s_v| bound
  int refine_max_iterations = 100;     ///< LM iterations
  /// LM only: adds weight x P x sum over free vehicles of |plausibility_excess|^2
  /// (vehicle/plausible_half_car.h) to the minimised S / N = P J: a search that leaves the
  /// ranges of road vehicles pays for it as for a disagreement. 0: off.
  double plausibility_weight = 1.0;
  PlausibleHalfCarRanges plausible_ranges{};
  /// solve_fleet_consensus only (improved half-car): the search takes the spread of the
  /// passes' noise twin off the data's (noise_twin.h).
  bool subtract_noise_spread = true;
  NelderMeadOptions nelder_mead{};

  /// Known calibrations, indexed like FleetData::vehicle_ids (empty or nullopt = unknown).
  /// Held fixed in every mode (this also fixes that vehicle's scale).
  std::vector<std::optional<double>> anchor_m_over_k_s2;
  std::vector<std::optional<HalfCarParameters>> anchor_half_car;
};

struct ConsensusResult {
  VehicleModel model = VehicleModel::sprung_mass;
  std::vector<std::string> vehicle_ids;
  /// Sprung mass: the identifiable group per vehicle; `sprung` holds the (m, k) found
  /// by CE (paper mode; only m/k is meaningful) or (m/k, 1) (improved).
  std::vector<double> m_over_k_s2;
  std::vector<SprungMassParameters> sprung;
  /// Half-car: parameters per vehicle (improved: ms = reference_ms_kg, the rest scaled).
  std::vector<HalfCarParameters> half_car;
  /// Half-car: per vehicle, the shift s_v its profiles were moved by (r(x) -> r(x + s_v),
  /// i.e. its chainage c -> c - s_v); zeros unless search_vehicle_shift. consensus_m,
  /// spread_m and profiles are those of the shifted profiles.
  std::vector<double> vehicle_shift_m;

  std::vector<double> grid_m;
  /// Mean of all (detrended) profiles, after remove_drift (drift_removal.h).
  std::vector<double> consensus_m;
  /// Per grid point: standard deviation across profiles (population, divisor P).
  std::vector<double> spread_m;
  /// The detrended profiles, G x P.
  Eigen::MatrixXd profiles;

  double objective = 0.0;       ///< FleetObjective's J at the result
  /// noise_corrected_objective on the profile band where a noise twin was used; NaN otherwise.
  double noise_corrected_objective = std::numeric_limits<double>::quiet_NaN();
  int generations = 0;          ///< CE generations (0 if none)
  long long evaluations = 0;    ///< trial evaluations (CE + refine; LM Jacobian columns count)
  int refine_iterations = 0;
  int design_rank = 0;          ///< sprung LSQ: rank of the design (= free vehicles when well posed)
  std::string stop_reason;
  /// Half-car LM with ConsensusOptions::half_car_alternative_start: whether it was run, and
  /// whether its end (lower cost) was kept over the first start's.
  bool alternative_start_run = false;
  bool alternative_start_kept = false;
  /// ... and with ConsensusOptions::half_car_wheel_restart, whether the restart's end was kept.
  bool wheel_restart_kept = false;
  /// ... and the search's cost with the vehicles given a second start put back at it (the
  /// others, and every shift, as found) over the cost found: how much worse the data of this
  /// section find those starts (NaN when no second start was run).
  double alternative_start_cost_ratio = std::numeric_limits<double>::quiet_NaN();
};

/// noise_twin (improved half-car LM only; noise_twin.h): the passes' noise twin prepared
/// like `data`; its spread is taken off the data's in the search. Throws
/// std::invalid_argument if its passes or grid differ from the data's.
ConsensusResult solve_consensus(const FleetData& data, const ConsensusOptions& options = {},
                                const FleetData* noise_twin = nullptr);

// --- parameter maps used by the modes (public for tests and studies) -------------------

/// Improved half-car groups of one vehicle (see the header comment) and back, for a
/// wheelbase L and a reference body mass.
Eigen::Matrix<double, kHalfCarGroupCount, 1> half_car_groups(const HalfCarParameters& p);
HalfCarParameters half_car_from_groups(const Eigen::Ref<const Eigen::VectorXd>& groups, double wheelbase_m,
                                       double ms_kg);

/// A profile on a grid of spacing_m moved along the road: out(x_j) = in(x_j + shift_m),
/// cubic (Catmull-Rom) interpolation, the ends held constant.
Eigen::VectorXd shifted_on_grid(const Eigen::Ref<const Eigen::VectorXd>& profile, double spacing_m, double shift_m);

/// The consensus result's profile statistics from per-vehicle parameters (no search);
/// half-car: each vehicle's profiles shifted by shift_m (per vehicle, empty: none).
ConsensusResult evaluate_consensus(const FleetObjective& objective, std::span<const HalfCarParameters> per_vehicle,
                                   std::span<const double> shift_m = {});
ConsensusResult evaluate_consensus(const FleetObjective& objective, std::span<const double> m_over_k_per_vehicle);
/// Half-car: the J the search minimises with a noise twin (noise_twin.h), without the
/// plausibility penalty: (S - S_n) / (P (N - N_n)), floored at 5 % of S and 50 % of N; each
/// vehicle's profiles shifted by shift_m (empty: none) in both.
double noise_corrected_objective(const FleetObjective& objective, const FleetObjective& twin,
                                 std::span<const HalfCarParameters> per_vehicle, std::span<const double> shift_m = {});
/// The same from profiles already made: `profiles` and `twin_profiles` as evaluate_consensus
/// returns them (ConsensusResult::profiles: shifted and detrended) for the same parameters
/// and shifts on `objective`'s and `twin`'s data; the same value to the last bit.
double noise_corrected_objective(const FleetObjective& objective, const FleetObjective& twin,
                                 const Eigen::MatrixXd& profiles, const Eigen::MatrixXd& twin_profiles);

}  // namespace roadfleet
