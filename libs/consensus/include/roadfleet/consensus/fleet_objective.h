#pragma once
// The fleet consensus objective (Keenahan et al. 2019, Eq. 32-33).
//
// The paper averages the profiles the fleet's vehicles compute with their trial
// parameters (Eq. 32, r_mean(x) = (1/N) sum_i r_i(x)) and minimises the squared
// disagreement with that mean over the road (Eq. 33, sum_i sum_x (r_i(x) - r_mean(x))^2).
// What is implemented, with P profiles on the G points of the common grid (a half-car
// pass gives two profiles, front and rear axle: two observations of the same road):
//
//   1. r_p = profile of trial parameters, resampled on the grid (linear interpolation);
//   2. r_p <- r_p - (least-squares line of r_p over the grid)   [ProfileDetrend::Linear]
//      or r_p - mean(r_p)                                         [ProfileDetrend::Mean]:
//      each profile's datum and residual drift are unknown and must not count as
//      disagreement (the body motion itself is detrended once in prepare_fleet_data);
//   3. r_mean_g = (1/P) sum_p r_pg                                  (Eq. 32)
//   4. S = sum_p sum_g (r_pg - r_mean_g)^2                          (Eq. 33)
//   5. J = S / (P sum_g r_mean_g^2)            [normalise = true, the default]
//      J = S / (P G)                           [normalise = false: mean square, m^2]
//
// Normalised, J is the fleet's disagreement as a fraction of the consensus profile's
// power: it is invariant to a common scaling of all profiles, so a parameter set that
// shrinks every profile towards zero (the degenerate way to make them "agree") gains
// nothing; unnormalised, S would reward it. J = 0 iff all profiles agree.
//
// Exact invariance: scaling one half-car vehicle's masses, inertia, stiffnesses and
// dampings by a common factor leaves its profiles, and hence J, unchanged (see
// invert_half_car.h). Sprung mass: r = x + (m/k) a depends on m/k only.
//
// Evaluation is batched: many trials per sweep over the data, lanes = trials inside the
// sample loop (vectorised), blocks of lanes spread over threads. Every trial's cost is
// computed by the same arithmetic whatever the batch, block or thread count, so results
// are deterministic. Nothing is allocated per trial.
#include <Eigen/Core>
#include <span>
#include <vector>

#include "roadfleet/consensus/fleet_data.h"
#include "roadfleet/signal/butterworth.h"
#include "roadfleet/vehicle/half_car.h"

namespace roadfleet {

enum class ProfileDetrend { Mean, Linear };

struct FleetObjectiveOptions {
  ProfileDetrend detrend = ProfileDetrend::Linear;
  bool normalise = true;
  // What is compared of each profile (the calibration search sets these; 0: all of it):
  /// > 0: low-passed on the grid at this wavelength (zero-phase Butterworth, order 4), so
  /// every pass brings the same band of road whatever its speed. The measured signals are
  /// band-limited in time at one cut-off for the fleet's highest speed, so a slow pass (or
  /// the slow stretch of a stop-and-go pass) keeps wavelengths a fast one has lost.
  double profile_lowpass_wavelength_m = 0.0;
  /// > 0: high-passed at this wavelength (zero-phase Butterworth, order 2). What each
  /// pass's double integration leaves at long wavelengths differs between passes even with
  /// the true parameters, and IRI does not see it (its band ends at 30 m).
  double profile_highpass_wavelength_m = 0.0;
  /// Grid points this close to either end are not compared: the inverse's unknown initial
  /// state and the filters' end effects live there.
  double compared_end_trim_m = 0.0;
  /// >= 2 increasing wavelengths (m): J is the mean over the bands between them of each
  /// band's own normalised spread, J = (1/B) sum_b S_b / (P N_b) (normalise only). Band 0
  /// holds everything shorter than edges[1] (a high-pass: edges[0] only names it, no cut in
  /// space, see profile_lowpass_wavelength_m); band b > 0 is the zero-phase Butterworth
  /// band-pass [edges[b], edges[b+1]].
  /// Why: with one ratio S / N the wavelengths where the passes agree least relative to
  /// their power pull the search to damp them in every vehicle alike (N, dominated by the
  /// long wavelengths of a road's n^-2 spectrum, hardly moves): IRI came out 7 % low with
  /// body frequencies right and tyres 10-20 % too stiff (seed 297). Per band, a gain common
  /// to all profiles leaves J unchanged (D34). Empty: one band.
  std::vector<double> band_edges_m;
  /// Threads over blocks of trials (0 = hardware concurrency).
  unsigned threads = 1;
};

/// band_edges_m as FleetObjectiveOptions takes it: empty, or >= 2 strictly increasing
/// wavelengths, the first above min_wavelength_m.
inline bool valid_band_edges(std::span<const double> e, double min_wavelength_m) {
  if (e.empty()) return true;
  if (e.size() == 1 || !(e.front() > min_wavelength_m)) return false;
  for (std::size_t i = 1; i < e.size(); ++i)
    if (!(e[i] > e[i - 1])) return false;
  return true;
}

class FleetObjective {
 public:
  /// Trials per vectorised sweep over a pass.
  static constexpr int kLanes = 8;

  FleetObjective(const FleetData& data, FleetObjectiveOptions options = {});

  const FleetData& data() const { return *data_; }
  const FleetObjectiveOptions& options() const { return options_; }

  /// Half-car: params holds trials x vehicles, trial-major (params[t * V + v]); cost
  /// has one entry per trial.
  void evaluate(std::span<const HalfCarParameters> params, std::span<double> cost) const;
  /// Sprung mass: m_over_k holds trials x vehicles (s^2), trial-major.
  void evaluate(std::span<const double> m_over_k_s2, std::span<double> cost) const;

  double operator()(std::span<const HalfCarParameters> per_vehicle) const;
  double operator()(std::span<const double> m_over_k_per_vehicle) const;

  /// The profiles of one trial on the grid before the per-profile detrend, G x P
  /// (column 2 p + axle for half-cars, axle 0 front; column p for sprung mass).
  Eigen::MatrixXd profiles(std::span<const HalfCarParameters> per_vehicle) const;
  Eigen::MatrixXd profiles(std::span<const double> m_over_k_per_vehicle) const;

  /// Raw profiles of pass `pass` (half-car) for up to kLanes parameter sets at once:
  /// front and rear point to G x kLanes arrays, lane-minor (front[g * kLanes + lane]);
  /// lanes beyond lanes.size() repeat the last one.
  void pass_profiles(std::size_t pass, std::span<const HalfCarParameters> lanes, double* front, double* rear) const;
  /// Each column minus its mean or least-squares line, as configured (step 2), then
  /// filtered and its trimmed ends set to zero (the options above): what is compared
  /// (with band_edges_m the ends are kept: compared_band filters, then leaves them out).
  void detrend_columns(Eigen::MatrixXd& profiles) const;
  /// Cost from profiles already on the grid (G x P), detrended as configured first.
  double cost_of_profiles(Eigen::MatrixXd profiles) const;
  /// Bands J is averaged over (band_edges_m; 1 without).
  std::size_t band_count() const { return split_.empty() ? 1 : split_.size(); }
  bool splits_bands() const { return !split_.empty(); }
  /// Band b of columns already through detrend_columns: the compared grid points only (the
  /// trimmed ends left out), every step-th of them in band b > 0, which holds nothing
  /// shorter than edges[b] (step = edges[b] / (4 spacing)): a band's S_b / N_b does not
  /// depend on how densely its band-limited profiles are sampled. Without bands: a copy.
  Eigen::MatrixXd compared_band(const Eigen::MatrixXd& detrended, std::size_t b) const;

 private:
  template <class Block>
  void run_blocks(std::size_t trials, const Block& block) const;

  const FleetData* data_;
  FleetObjectiveOptions options_;
  std::vector<Biquad> band_;           // low- and high-pass sections on the grid; empty: none
  std::size_t trim_ = 0;               // grid points not compared at each end
  std::vector<std::vector<Biquad>> split_;  // band_edges_m's bands; empty: one band
  std::vector<std::size_t> step_;           // grid points per compared sample, per band
  std::vector<double> centred_index_;  // t_g - mean, for the linear detrend
  double centred_index_sq_ = 0.0;
};

}  // namespace roadfleet
