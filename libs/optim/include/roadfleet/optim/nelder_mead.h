#pragma once
// Nelder-Mead simplex minimisation with box bounds, for the local refine step after the
// Cross-Entropy search. Derivative-free, so it suits objectives computed by simulation.
//
// Iteration on the simplex v_0..v_d sorted by cost (f_0 best, f_d worst), centroid c of
// v_0..v_{d-1}:  reflection  x_r = c + rho (c - v_d); expansion x_e = c + chi (x_r - c);
// outside / inside contraction x_c = c +- gamma (x_r - c) / (c - v_d); shrink
// v_i <- v_0 + delta (v_i - v_0). Coefficients: standard (rho, chi, gamma, delta) =
// (1, 2, 1/2, 1/2), or with `adaptive` and d >= 2 those of Gao & Han (2012):
// (1, 1 + 2/d, 3/4 - 1/(2d), 1 - 1/d), which keep the method effective in higher
// dimension.
//
// Bounds: every point is projected (clamped) onto [lower, upper] before it is evaluated
// and stored, so the objective never sees a point outside. A simplex may flatten against
// a bound; the restarts below rebuild it.
#include <Eigen/Core>
#include <string_view>

#include "roadfleet/optim/objective.h"

namespace roadfleet {

struct NelderMeadOptions {
  /// Bounds (empty = unbounded; entries may be +-infinity).
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
  /// Initial simplex: v_i = x0 + step_i e_i (or x0 - step_i e_i if that leaves the
  /// bounds). Empty: step_i = 0.05 |x0_i|, or 0.00025 where x0_i = 0 (as MATLAB's
  /// fminsearch). Entries must be > 0.
  Eigen::VectorXd initial_step;
  /// Converged when, in every dimension, max_i |v_i - v_0| <= x_tolerance * step_i
  /// (relative to the initial simplex, hence scale-free) AND
  /// (f_d - f_0 <= f_tolerance_abs + f_tolerance_rel * |f_0|, or every vertex within
  /// 8 ulps of v_0: a simplex collapsed to rounding cannot progress).
  double x_tolerance = 1e-8;
  double f_tolerance_abs = 0.0;
  double f_tolerance_rel = 1e-12;
  /// Hard limit on objective evaluations (over all restarts).
  int max_evaluations = 20000;
  /// After convergence, rebuild a fresh simplex (initial_step sized) at the best point
  /// and continue, up to this many times; stops early if a restart does not improve the
  /// best cost by more than f_tolerance. Guards against a collapsed simplex.
  int max_restarts = 2;
  bool adaptive = true;
};

enum class NelderMeadStop { Converged, MaxEvaluations };
std::string_view to_string(NelderMeadStop reason);

struct NelderMeadResult {
  Eigen::VectorXd x;
  double f = 0;
  int evaluations = 0;
  int iterations = 0;
  int restarts = 0;
  NelderMeadStop stop_reason = NelderMeadStop::MaxEvaluations;
};

/// Minimises `objective` from x0 (clamped into the bounds first). Throws
/// std::invalid_argument (naming the field) on inconsistent sizes, lower > upper or a
/// non-positive step. NaN costs count as +infinity.
NelderMeadResult nelder_mead_minimize(const TrialObjective& objective, const Eigen::VectorXd& x0,
                                      const NelderMeadOptions& options = {});

}  // namespace roadfleet
