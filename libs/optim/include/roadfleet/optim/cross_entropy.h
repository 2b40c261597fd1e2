#pragma once
// Cross-Entropy minimisation (Rubinstein & Kroese, "The Cross-Entropy Method", 2004) with
// independent normal sampling, truncated to box bounds, and "injection" (Botev & Kroese
// 2004) as used by Keenahan, Ren & O'Brien (2019) for the fleet consensus
// (config/paper/keenahan2019.yaml `cross_entropy`).
//
// One generation g (n = population, d = dimension, k = ceil(elite_fraction * n)):
//   1. draw n trials x_j, coordinate i ~ N(mu_i, sigma_i^2) truncated to [lower_i, upper_i]
//      (resampled, never clipped: see TruncatedNormalSampler);
//   2. evaluate all n costs at once (BatchObjective), NaN counts as +infinity;
//   3. elite E = the k trials of lowest cost (ties broken by lower column index);
//      elite threshold gamma_g = the largest cost in E;
//   4. elite statistics  m_i = (1/k) sum_{j in E} x_ji,  s_i = sqrt((1/k) sum_{j in E} (x_ji - m_i)^2)
//      (maximum-likelihood estimates, divisor k);
//   5. smoothed update  mu <- alpha m + (1 - alpha) mu,   sigma <- beta s + (1 - beta) sigma
//      (alpha = mean_smoothing, beta = std_smoothing, 1 = no smoothing);
//   6. the best trial ever evaluated is kept and reported (elitism of the result; it is
//      not re-inserted into the population).
// The inner loop allocates nothing per generation: the population matrix, cost vector,
// index buffer and statistics are allocated once per call.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <string_view>
#include <vector>

#include "roadfleet/optim/objective.h"

namespace roadfleet {

struct CrossEntropyOptions {
  /// Trials per generation, n >= 2.
  int population = 500;
  /// Elite share; the elite is the best ceil(elite_fraction * n) trials (at least 1).
  /// 0.10 is the paper's value.
  double elite_fraction = 0.10;
  /// alpha in mu <- alpha m + (1 - alpha) mu, in (0, 1]; 1 means no smoothing.
  double mean_smoothing = 0.8;
  /// beta in sigma <- beta s + (1 - beta) sigma, in (0, 1]; 1 means no smoothing.
  double std_smoothing = 0.8;

  /// Per-dimension bounds; empty means unbounded; entries may be +-infinity. Trials are
  /// drawn from the truncated normal, so every trial passed to the objective satisfies
  /// lower <= x <= upper. initial_mean must lie inside.
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
  /// Starting sampling distribution; its size is the problem dimension. initial_std
  /// entries must be >= 0; a 0 entry fixes that coordinate at its mean.
  Eigen::VectorXd initial_mean;
  Eigen::VectorXd initial_std;

  /// Hard limit on generations (each costs `population` evaluations).
  int max_generations = 1000;
  /// Converged when sigma_i / initial_std_i < std_tolerance in every dimension
  /// (dimensions with initial_std_i = 0 count as converged). Triggers an injection if
  /// any is left, else stops with StdConverged.
  double std_tolerance = 1e-6;
  /// Stall rule: stop when the best-ever cost improved by no more than
  /// stall_tolerance * |best N generations ago| over the last N = stall_generations
  /// generations (counted from the last injection, so an injection gets N generations
  /// to pay off). stall_generations = 0 disables the rule.
  int stall_generations = 50;
  double stall_tolerance = 1e-12;
  /// Stop as soon as the best cost is <= target (default: never).
  double target = -std::numeric_limits<double>::infinity();

  /// Injection (Botev & Kroese 2004; Keenahan et al. 2019 via Casero, Gonzalez & Covian
  /// 2014): when the std has converged and fewer than max_injections have been used,
  /// the sampling distribution is reset to mean = best point so far and, for the j-th
  /// injection (j = 1, 2, ...),
  ///     sigma = initial_std / max(1, j - 1)
  /// i.e. the first two resets go back to the initial std, then 1/2, 1/3, ... of it
  /// (shrinking in inverse proportion to the number of injections). 0 disables.
  int max_injections = 0;

  /// Seed of the std::mt19937_64 that draws every trial: same seed, same options, same
  /// (deterministic) objective => bit-identical result, whatever the thread count.
  std::uint64_t seed = 1;

  /// Threads evaluating trials in the per-trial (TrialObjective) overload only; 0 means
  /// std::thread::hardware_concurrency(). The population is split into contiguous
  /// blocks of columns, one per thread, so each cost is computed exactly as with one
  /// thread. The objective must then be safe to call concurrently.
  unsigned threads = 1;
};

enum class CrossEntropyStop {
  StdConverged,     ///< std below tolerance everywhere and no injection left
  Stalled,          ///< best cost not improved over stall_generations
  TargetReached,    ///< best cost <= target
  MaxGenerations,   ///< generation budget used up
  StoppedByCallback ///< the progress callback returned false
};

std::string_view to_string(CrossEntropyStop reason);

/// Passed to the progress callback once per generation, after the update (and after an
/// injection, if one happened this generation). The references are valid only during
/// the call.
struct CrossEntropyProgress {
  int generation;                   ///< 1 for the first generation
  long long evaluations;            ///< objective evaluations so far
  double best_objective;            ///< best cost ever
  const Eigen::VectorXd& best_point;
  double generation_best;           ///< best cost in this generation
  double elite_threshold;           ///< gamma_g: worst cost inside this generation's elite
  const Eigen::VectorXd& mean;      ///< sampling mean for the next generation
  const Eigen::VectorXd& std;       ///< sampling std for the next generation
  int injections_used;
  bool injected;                    ///< an injection happened at this generation
};

/// Return false to stop the run after this generation (stop reason StoppedByCallback,
/// unless another rule stopped it at the same generation).
using CrossEntropyCallback = std::function<bool(const CrossEntropyProgress&)>;

struct CrossEntropyResult {
  Eigen::VectorXd best_point;
  double best_objective = std::numeric_limits<double>::infinity();
  int generations = 0;
  long long evaluations = 0;
  int injections_used = 0;
  CrossEntropyStop stop_reason = CrossEntropyStop::MaxGenerations;
  /// Best-ever cost after each generation (non-increasing), size = generations.
  std::vector<double> best_history;
  /// Best cost within each generation, size = generations.
  std::vector<double> generation_best_history;
  /// Sampling distribution at the end.
  Eigen::VectorXd final_mean;
  Eigen::VectorXd final_std;
};

/// Validates the options (std::invalid_argument naming the field) and minimises.
/// Throws std::runtime_error if the objective resizes cost_out; exceptions thrown by
/// the objective propagate.
CrossEntropyResult cross_entropy_minimize(const BatchObjective& objective, const CrossEntropyOptions& options,
                                          const CrossEntropyCallback& on_generation = {});

/// Convenience: evaluates a per-trial objective over the population on options.threads
/// threads (a pool created once per call, not per generation).
CrossEntropyResult cross_entropy_minimize(const TrialObjective& objective, const CrossEntropyOptions& options,
                                          const CrossEntropyCallback& on_generation = {});

/// Throws std::invalid_argument (message names the field) if the options are unusable.
void validate(const CrossEntropyOptions& options);

}  // namespace roadfleet
