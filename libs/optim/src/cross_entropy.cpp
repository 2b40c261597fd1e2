#include "roadfleet/optim/cross_entropy.h"

#include <algorithm>
#include <barrier>
#include <cmath>
#include <exception>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>

#include "roadfleet/optim/truncated_normal.h"

namespace roadfleet {

std::string_view to_string(CrossEntropyStop reason) {
  switch (reason) {
    case CrossEntropyStop::StdConverged: return "std_converged";
    case CrossEntropyStop::Stalled: return "stalled";
    case CrossEntropyStop::TargetReached: return "target_reached";
    case CrossEntropyStop::MaxGenerations: return "max_generations";
    case CrossEntropyStop::StoppedByCallback: return "stopped_by_callback";
  }
  return "unknown";
}

namespace {

[[noreturn]] void bad(const std::string& field, const std::string& what) {
  throw std::invalid_argument("CrossEntropyOptions." + field + ": " + what);
}

std::string num(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

}  // namespace

void validate(const CrossEntropyOptions& o) {
  const Eigen::Index d = o.initial_mean.size();
  if (d == 0) bad("initial_mean", "empty (its size is the problem dimension)");
  if (o.initial_std.size() != d)
    bad("initial_std", "size " + std::to_string(o.initial_std.size()) + " != dimension " + std::to_string(d));
  if (o.lower.size() != 0 && o.lower.size() != d)
    bad("lower", "size " + std::to_string(o.lower.size()) + " != dimension " + std::to_string(d));
  if (o.upper.size() != 0 && o.upper.size() != d)
    bad("upper", "size " + std::to_string(o.upper.size()) + " != dimension " + std::to_string(d));
  for (Eigen::Index i = 0; i < d; ++i) {
    const std::string at = "[" + std::to_string(i) + "]";
    if (!std::isfinite(o.initial_mean[i])) bad("initial_mean" + at, "not finite");
    if (!(o.initial_std[i] >= 0) || !std::isfinite(o.initial_std[i]))
      bad("initial_std" + at, num(o.initial_std[i]) + " must be finite and >= 0");
    const double lo = o.lower.size() ? o.lower[i] : -INFINITY;
    const double hi = o.upper.size() ? o.upper[i] : INFINITY;
    if (std::isnan(lo)) bad("lower" + at, "NaN");
    if (std::isnan(hi)) bad("upper" + at, "NaN");
    if (lo > hi) bad("lower" + at, num(lo) + " > upper " + num(hi));
    if (o.initial_mean[i] < lo || o.initial_mean[i] > hi)
      bad("initial_mean" + at, num(o.initial_mean[i]) + " outside [" + num(lo) + ", " + num(hi) + "]");
  }
  if (o.population < 2) bad("population", std::to_string(o.population) + " < 2");
  if (!(o.elite_fraction > 0 && o.elite_fraction <= 1)) bad("elite_fraction", num(o.elite_fraction) + " not in (0, 1]");
  if (!(o.mean_smoothing > 0 && o.mean_smoothing <= 1)) bad("mean_smoothing", num(o.mean_smoothing) + " not in (0, 1]");
  if (!(o.std_smoothing > 0 && o.std_smoothing <= 1)) bad("std_smoothing", num(o.std_smoothing) + " not in (0, 1]");
  if (o.max_generations < 1) bad("max_generations", std::to_string(o.max_generations) + " < 1");
  if (!(o.std_tolerance >= 0)) bad("std_tolerance", num(o.std_tolerance) + " < 0");
  if (o.stall_generations < 0) bad("stall_generations", std::to_string(o.stall_generations) + " < 0");
  if (!(o.stall_tolerance >= 0)) bad("stall_tolerance", num(o.stall_tolerance) + " < 0");
  if (std::isnan(o.target)) bad("target", "NaN");
  if (o.max_injections < 0) bad("max_injections", std::to_string(o.max_injections) + " < 0");
}

CrossEntropyResult cross_entropy_minimize(const BatchObjective& objective, const CrossEntropyOptions& o,
                                          const CrossEntropyCallback& on_generation) {
  validate(o);
  if (!objective) throw std::invalid_argument("cross_entropy_minimize: empty objective");
  const Eigen::Index d = o.initial_mean.size();
  const Eigen::Index n = o.population;
  const Eigen::Index k =
      std::clamp<Eigen::Index>(static_cast<Eigen::Index>(std::ceil(o.elite_fraction * static_cast<double>(n) - 1e-9)),
                               1, n);
  const Eigen::VectorXd lower = o.lower.size() ? o.lower : Eigen::VectorXd::Constant(d, -INFINITY);
  const Eigen::VectorXd upper = o.upper.size() ? o.upper : Eigen::VectorXd::Constant(d, INFINITY);

  // Every buffer of the loop is allocated here, once.
  Eigen::MatrixXd trials(d, n);
  Eigen::VectorXd cost(n);
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  Eigen::VectorXd mean = o.initial_mean;
  Eigen::VectorXd sigma = o.initial_std;
  Eigen::VectorXd elite_mean(d), elite_var(d);
  Eigen::VectorXd best_point = o.initial_mean;
  double best = std::numeric_limits<double>::infinity();

  CrossEntropyResult r;
  const auto reserve = static_cast<std::size_t>(std::min(o.max_generations, 100000));
  r.best_history.reserve(reserve);
  r.generation_best_history.reserve(reserve);

  std::vector<char> unbounded(static_cast<std::size_t>(d));  // fast path, same distribution
  for (Eigen::Index i = 0; i < d; ++i)
    unbounded[static_cast<std::size_t>(i)] = std::isinf(lower[i]) && std::isinf(upper[i]);
  TruncatedNormalSampler sample(o.seed);
  int stall_base = 1;  // earliest generation the stall window may look back to
  bool have_best = false;

  for (int g = 1; g <= o.max_generations; ++g) {
    // 1. Population, column by column (the draw order fixes the random stream).
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = 0; i < d; ++i)
        trials(i, j) = unbounded[static_cast<std::size_t>(i)] ? mean[i] + sigma[i] * sample.standard_normal()
                                                               : sample(mean[i], sigma[i], lower[i], upper[i]);

    // 2. Costs.
    objective(trials, cost);
    if (cost.size() != n)
      throw std::runtime_error("cross_entropy_minimize: objective resized cost_out to " +
                               std::to_string(cost.size()) + ", expected " + std::to_string(n));
    for (Eigen::Index j = 0; j < n; ++j)
      if (std::isnan(cost[j])) cost[j] = std::numeric_limits<double>::infinity();
    r.evaluations += n;

    // 3. Elite: k lowest costs, ties by index (a strict weak order, so deterministic).
    std::iota(order.begin(), order.end(), Eigen::Index{0});
    const auto less = [&cost](Eigen::Index a, Eigen::Index b) {
      return cost[a] < cost[b] || (cost[a] == cost[b] && a < b);
    };
    std::nth_element(order.begin(), order.begin() + (k - 1), order.end(), less);
    const double threshold = cost[order[static_cast<std::size_t>(k - 1)]];
    const Eigen::Index gen_best_j = *std::min_element(order.begin(), order.begin() + k, less);
    const double gen_best = cost[gen_best_j];
    if (!have_best || gen_best < best) {
      best = gen_best;
      best_point = trials.col(gen_best_j);
      have_best = true;
    }

    // 4-5. Elite statistics (divisor k) and smoothed update.
    elite_mean.setZero();
    for (Eigen::Index e = 0; e < k; ++e) elite_mean += trials.col(order[static_cast<std::size_t>(e)]);
    elite_mean /= static_cast<double>(k);
    elite_var.setZero();
    for (Eigen::Index e = 0; e < k; ++e)
      elite_var += (trials.col(order[static_cast<std::size_t>(e)]) - elite_mean).array().square().matrix();
    elite_var /= static_cast<double>(k);
    mean = o.mean_smoothing * elite_mean + (1.0 - o.mean_smoothing) * mean;
    sigma = o.std_smoothing * elite_var.cwiseSqrt() + (1.0 - o.std_smoothing) * sigma;
    // The smoothed mean is a convex combination of points inside the box; clamp only
    // against rounding.
    mean = mean.cwiseMax(lower).cwiseMin(upper);

    r.best_history.push_back(best);
    r.generation_best_history.push_back(gen_best);
    r.generations = g;

    // Stopping rules, in priority order.
    bool stop = false;
    bool injected = false;
    if (best <= o.target) {
      r.stop_reason = CrossEntropyStop::TargetReached;
      stop = true;
    }
    if (!stop) {
      bool converged = true;
      for (Eigen::Index i = 0; i < d && converged; ++i)
        if (o.initial_std[i] > 0 && !(sigma[i] < o.std_tolerance * o.initial_std[i])) converged = false;
      if (converged) {
        if (r.injections_used < o.max_injections) {
          ++r.injections_used;
          const double shrink = std::max(1, r.injections_used - 1);
          mean = best_point;
          sigma = o.initial_std / shrink;
          injected = true;
          stall_base = g;
        } else {
          r.stop_reason = CrossEntropyStop::StdConverged;
          stop = true;
        }
      }
    }
    if (!stop && o.stall_generations > 0 && g - stall_base >= o.stall_generations) {
      const double before = r.best_history[static_cast<std::size_t>(g - 1 - o.stall_generations)];
      if (before - best <= o.stall_tolerance * std::abs(before)) {
        r.stop_reason = CrossEntropyStop::Stalled;
        stop = true;
      }
    }
    if (!stop && g == o.max_generations) {
      r.stop_reason = CrossEntropyStop::MaxGenerations;
      stop = true;
    }
    if (on_generation) {
      const CrossEntropyProgress p{g,         r.evaluations, best, best_point, gen_best, threshold,
                                   mean,      sigma,         r.injections_used, injected};
      if (!on_generation(p) && !stop) {
        r.stop_reason = CrossEntropyStop::StoppedByCallback;
        stop = true;
      }
    }
    if (stop) break;
  }

  r.best_point = std::move(best_point);
  r.best_objective = best;
  r.final_mean = std::move(mean);
  r.final_std = std::move(sigma);
  return r;
}

namespace {

// Fixed pool evaluating a per-trial objective over contiguous column blocks. Created once
// per minimisation; two barriers per generation hand the work over and back.
class TrialPool {
 public:
  TrialPool(const TrialObjective& f, unsigned threads, Eigen::Index dim)
      : f_(f),
        threads_(threads),
        start_(static_cast<std::ptrdiff_t>(threads)),
        done_(static_cast<std::ptrdiff_t>(threads)),
        x_(threads, Eigen::VectorXd(dim)),
        errors_(threads) {
    workers_.reserve(threads - 1);
    for (unsigned w = 1; w < threads; ++w) workers_.emplace_back([this, w] { loop(w); });
  }
  ~TrialPool() {
    quit_ = true;
    start_.arrive_and_wait();
    for (auto& t : workers_) t.join();
  }
  TrialPool(const TrialPool&) = delete;
  TrialPool& operator=(const TrialPool&) = delete;

  void operator()(const Eigen::MatrixXd& trials, Eigen::VectorXd& cost) {
    trials_ = &trials;
    cost_ = &cost;
    start_.arrive_and_wait();
    run(0);
    done_.arrive_and_wait();
    for (auto& e : errors_)
      if (e) {
        auto copy = e;
        for (auto& x : errors_) x = nullptr;
        std::rethrow_exception(copy);
      }
  }

 private:
  void loop(unsigned w) {
    for (;;) {
      start_.arrive_and_wait();
      if (quit_) return;
      run(w);
      done_.arrive_and_wait();
    }
  }
  void run(unsigned w) {
    try {
      const Eigen::Index n = trials_->cols();
      const Eigen::Index begin = n * w / threads_, end = n * (w + 1) / threads_;
      Eigen::VectorXd& x = x_[w];
      for (Eigen::Index j = begin; j < end; ++j) {
        x = trials_->col(j);
        (*cost_)[j] = f_(x);
      }
    } catch (...) {
      errors_[w] = std::current_exception();
    }
  }

  const TrialObjective& f_;
  const unsigned threads_;
  std::barrier<> start_, done_;
  std::vector<Eigen::VectorXd> x_;
  std::vector<std::exception_ptr> errors_;
  std::vector<std::thread> workers_;
  const Eigen::MatrixXd* trials_ = nullptr;
  Eigen::VectorXd* cost_ = nullptr;
  bool quit_ = false;  // written before a barrier, read after it
};

}  // namespace

CrossEntropyResult cross_entropy_minimize(const TrialObjective& objective, const CrossEntropyOptions& o,
                                          const CrossEntropyCallback& on_generation) {
  if (!objective) throw std::invalid_argument("cross_entropy_minimize: empty objective");
  validate(o);
  unsigned threads = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  threads = std::min<unsigned>(threads, static_cast<unsigned>(o.population));
  const Eigen::Index d = o.initial_mean.size();
  if (threads <= 1) {
    Eigen::VectorXd x(d);
    const BatchObjective serial = [&](const Eigen::MatrixXd& trials, Eigen::VectorXd& cost) {
      for (Eigen::Index j = 0; j < trials.cols(); ++j) {
        x = trials.col(j);
        cost[j] = objective(x);
      }
    };
    return cross_entropy_minimize(serial, o, on_generation);
  }
  TrialPool pool(objective, threads, d);
  const BatchObjective parallel = [&pool](const Eigen::MatrixXd& trials, Eigen::VectorXd& cost) { pool(trials, cost); };
  return cross_entropy_minimize(parallel, o, on_generation);
}

}  // namespace roadfleet
