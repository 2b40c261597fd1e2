#include "roadfleet/optim/nelder_mead.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace roadfleet {

std::string_view to_string(NelderMeadStop reason) {
  switch (reason) {
    case NelderMeadStop::Converged: return "converged";
    case NelderMeadStop::MaxEvaluations: return "max_evaluations";
  }
  return "unknown";
}

namespace {

[[noreturn]] void bad(const std::string& field, const std::string& what) {
  throw std::invalid_argument("NelderMeadOptions." + field + ": " + what);
}

}  // namespace

NelderMeadResult nelder_mead_minimize(const TrialObjective& objective, const Eigen::VectorXd& x0,
                                      const NelderMeadOptions& o) {
  if (!objective) throw std::invalid_argument("nelder_mead_minimize: empty objective");
  const Eigen::Index d = x0.size();
  if (d == 0) throw std::invalid_argument("nelder_mead_minimize: x0 is empty");
  if (o.lower.size() != 0 && o.lower.size() != d) bad("lower", "size " + std::to_string(o.lower.size()) + " != dimension");
  if (o.upper.size() != 0 && o.upper.size() != d) bad("upper", "size " + std::to_string(o.upper.size()) + " != dimension");
  if (o.initial_step.size() != 0 && o.initial_step.size() != d)
    bad("initial_step", "size " + std::to_string(o.initial_step.size()) + " != dimension");
  if (o.max_evaluations < 1) bad("max_evaluations", "< 1");
  if (o.max_restarts < 0) bad("max_restarts", "< 0");
  if (!(o.x_tolerance >= 0)) bad("x_tolerance", "< 0");
  if (!(o.f_tolerance_abs >= 0)) bad("f_tolerance_abs", "< 0");
  if (!(o.f_tolerance_rel >= 0)) bad("f_tolerance_rel", "< 0");
  const Eigen::VectorXd lower = o.lower.size() ? o.lower : Eigen::VectorXd::Constant(d, -INFINITY);
  const Eigen::VectorXd upper = o.upper.size() ? o.upper : Eigen::VectorXd::Constant(d, INFINITY);
  for (Eigen::Index i = 0; i < d; ++i) {
    if (std::isnan(lower[i]) || std::isnan(upper[i]) || lower[i] > upper[i])
      bad("lower", "[" + std::to_string(i) + "] not <= upper");
    if (!std::isfinite(x0[i])) throw std::invalid_argument("nelder_mead_minimize: x0[" + std::to_string(i) + "] not finite");
  }

  const auto project = [&](Eigen::VectorXd& x) { x = x.cwiseMax(lower).cwiseMin(upper); };
  Eigen::VectorXd start = x0;
  project(start);

  // Step per dimension, shrunk so at least one side of x0 stays within the bounds.
  Eigen::VectorXd step(d);
  for (Eigen::Index i = 0; i < d; ++i) {
    double s = o.initial_step.size() ? o.initial_step[i] : (start[i] != 0 ? 0.05 * std::abs(start[i]) : 0.00025);
    if (!(s > 0) || !std::isfinite(s)) bad("initial_step", "[" + std::to_string(i) + "] must be finite and > 0");
    const double room = std::max(upper[i] - start[i], start[i] - lower[i]);
    step[i] = std::min(s, room);  // 0 only if lower == upper: that coordinate is fixed
  }

  const bool adaptive = o.adaptive && d >= 2;
  const double dd = static_cast<double>(d);
  const double rho = 1.0;
  const double chi = adaptive ? 1.0 + 2.0 / dd : 2.0;
  const double gam = adaptive ? 0.75 - 0.5 / dd : 0.5;
  const double delta = adaptive ? 1.0 - 1.0 / dd : 0.5;

  NelderMeadResult r;
  const auto eval = [&](const Eigen::VectorXd& x) {
    ++r.evaluations;
    const double f = objective(x);
    return std::isnan(f) ? std::numeric_limits<double>::infinity() : f;
  };
  const auto budget_left = [&] { return r.evaluations < o.max_evaluations; };

  std::vector<Eigen::VectorXd> v(static_cast<std::size_t>(d + 1), Eigen::VectorXd(d));
  std::vector<double> f(static_cast<std::size_t>(d + 1));
  std::vector<std::size_t> idx(static_cast<std::size_t>(d + 1));
  Eigen::VectorXd c(d), xr(d), xe(d), xc(d);

  Eigen::VectorXd best_x = start;
  double best_f = eval(start);

  for (int attempt = 0;; ++attempt) {
    // Simplex at best_x.
    v[0] = best_x;
    f[0] = best_f;
    for (Eigen::Index i = 0; i < d; ++i) {
      auto& vi = v[static_cast<std::size_t>(i + 1)];
      vi = best_x;
      vi[i] = best_x[i] + step[i] <= upper[i] ? best_x[i] + step[i] : best_x[i] - step[i];
      project(vi);
      f[static_cast<std::size_t>(i + 1)] = budget_left() ? eval(vi) : std::numeric_limits<double>::infinity();
    }
    const double f_at_start = best_f;
    bool converged = false;

    while (budget_left()) {
      std::iota(idx.begin(), idx.end(), std::size_t{0});
      std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return f[a] < f[b]; });
      const std::size_t b0 = idx.front(), w = idx.back(), sw = idx[idx.size() - 2];

      // Convergence test.
      const double f_spread = f[w] - f[b0];
      bool x_ok = true;
      for (std::size_t j = 0; j < v.size() && x_ok; ++j)
        for (Eigen::Index i = 0; i < d && x_ok; ++i)
          if (std::abs(v[j][i] - v[b0][i]) > o.x_tolerance * step[i]) x_ok = false;
      // A simplex collapsed to a few ulps cannot improve any more, whatever f does
      // (f near 0 with f_tolerance_abs = 0 would otherwise never pass).
      bool collapsed = x_ok;
      for (std::size_t j = 0; j < v.size() && collapsed; ++j)
        for (Eigen::Index i = 0; i < d && collapsed; ++i)
          if (std::abs(v[j][i] - v[b0][i]) > 8 * std::numeric_limits<double>::epsilon() * std::abs(v[b0][i]))
            collapsed = false;
      if (x_ok && (collapsed || f_spread <= o.f_tolerance_abs + o.f_tolerance_rel * std::abs(f[b0]))) {
        converged = true;
        break;
      }
      ++r.iterations;

      c.setZero();
      for (std::size_t j = 0; j < v.size(); ++j)
        if (j != w) c += v[j];
      c /= dd;

      xr = c + rho * (c - v[w]);
      project(xr);
      const double fr = eval(xr);
      if (fr < f[b0]) {
        if (!budget_left()) {
          v[w] = xr, f[w] = fr;
          break;
        }
        xe = c + chi * (xr - c);
        project(xe);
        const double fe = eval(xe);
        if (fe < fr) v[w] = xe, f[w] = fe;
        else v[w] = xr, f[w] = fr;
        continue;
      }
      if (fr < f[sw]) {
        v[w] = xr, f[w] = fr;
        continue;
      }
      if (!budget_left()) break;
      const bool outside = fr < f[w];
      xc = outside ? Eigen::VectorXd(c + gam * (xr - c)) : Eigen::VectorXd(c + gam * (v[w] - c));
      project(xc);
      const double fc = eval(xc);
      if (fc < (outside ? fr : f[w])) {
        v[w] = xc, f[w] = fc;
        continue;
      }
      // Shrink towards the best vertex.
      for (std::size_t j = 0; j < v.size(); ++j) {
        if (j == b0) continue;
        if (!budget_left()) break;
        v[j] = v[b0] + delta * (v[j] - v[b0]);
        project(v[j]);
        f[j] = eval(v[j]);
      }
    }

    const std::size_t bi = static_cast<std::size_t>(std::min_element(f.begin(), f.end()) - f.begin());
    if (f[bi] < best_f) best_f = f[bi], best_x = v[bi];
    if (!converged) {
      r.stop_reason = NelderMeadStop::MaxEvaluations;
      break;
    }
    r.stop_reason = NelderMeadStop::Converged;
    // Restart only if the previous attempt made progress (the first always may).
    const bool improved = attempt == 0 || f_at_start - best_f > o.f_tolerance_abs + o.f_tolerance_rel * std::abs(best_f);
    if (attempt >= o.max_restarts || !improved || !budget_left()) break;
    ++r.restarts;
  }
  r.x = best_x;
  r.f = best_f;
  return r;
}

}  // namespace roadfleet
