#include "roadfleet/consensus/consensus.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "roadfleet/inverse/drift_removal.h"

namespace roadfleet {
namespace {

constexpr int NG = kHalfCarGroupCount;

ConsensusResult statistics(const FleetObjective& obj, Eigen::MatrixXd profiles) {
  const FleetData& d = obj.data();
  ConsensusResult r;
  r.model = d.model;
  r.vehicle_ids = d.vehicle_ids;
  r.grid_m = d.grid_m();
  r.objective = obj.cost_of_profiles(profiles);
  obj.detrend_columns(profiles);
  const Eigen::VectorXd mean = profiles.rowwise().mean();
  const std::vector<double> m(mean.data(), mean.data() + mean.size());
  r.consensus_m = remove_drift(m, d.spacing_m);
  r.spread_m.resize(d.grid_size);
  for (std::size_t j = 0; j < d.grid_size; ++j) {
    const auto row = profiles.row(static_cast<Eigen::Index>(j)).array();
    r.spread_m[j] = std::sqrt((row - mean(j)).square().mean());
  }
  r.profiles = std::move(profiles);
  return r;
}

std::vector<double> wheelbases(const FleetData& d) {
  std::vector<double> L(d.vehicle_count(), 0.0);
  for (const auto& p : d.passes)
    if (L[p.vehicle] == 0.0) L[p.vehicle] = p.wheelbase_m;
  return L;
}

template <class T>
std::optional<T> anchor_of(const std::vector<std::optional<T>>& a, std::size_t v) {
  return v < a.size() ? a[v] : std::nullopt;
}

// ---------------------------------------------------------------- sprung mass, improved
ConsensusResult sprung_least_squares(const FleetObjective& obj, const ConsensusOptions& o) {
  const FleetData& d = obj.data();
  const auto G = static_cast<Eigen::Index>(d.grid_size);
  const auto P = static_cast<Eigen::Index>(d.profile_count());
  const std::size_t V = d.vehicle_count();
  std::vector<int> column(V, -1);
  int free = 0;
  for (std::size_t v = 0; v < V; ++v)
    if (!anchor_of(o.anchor_m_over_k_s2, v)) column[v] = free++;
  // u_p = Pi x_p (+ anchored c_v Pi a_p), b_p = Pi a_p; residual of profile p:
  //   e_p = u_p + c_v(p) b_p - (1/P) sum_q (u_q + c_v(q) b_q)
  Eigen::MatrixXd U(G, P), B(G, P);
  for (Eigen::Index p = 0; p < P; ++p) {
    const auto& pass = d.passes[static_cast<std::size_t>(p)];
    U.col(p) = Eigen::Map<const Eigen::VectorXd>(pass.x_grid_m.data(), G);
    B.col(p) = Eigen::Map<const Eigen::VectorXd>(pass.a_grid_mps2.data(), G);
  }
  obj.detrend_columns(U);
  obj.detrend_columns(B);
  for (Eigen::Index p = 0; p < P; ++p)
    if (auto a = anchor_of(o.anchor_m_over_k_s2, d.passes[static_cast<std::size_t>(p)].vehicle))
      U.col(p) += *a * B.col(p);
  const Eigen::VectorXd umean = U.rowwise().mean();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(G * P, std::max(free, 1));
  Eigen::VectorXd rhs(G * P);
  Eigen::MatrixXd Bsum = Eigen::MatrixXd::Zero(G, std::max(free, 1));  // sum of b_q per free vehicle
  for (Eigen::Index p = 0; p < P; ++p) {
    const int c = column[d.passes[static_cast<std::size_t>(p)].vehicle];
    if (c >= 0) Bsum.col(c) += B.col(p);
  }
  for (Eigen::Index p = 0; p < P; ++p) {
    const int c = column[d.passes[static_cast<std::size_t>(p)].vehicle];
    auto rows = A.middleRows(p * G, G);
    rows = -Bsum / static_cast<double>(P);
    if (c >= 0) rows.col(c) += B.col(p);
    rhs.segment(p * G, G) = -(U.col(p) - umean);
  }
  ConsensusResult r;
  std::vector<double> c(V);
  int rank = 0;
  Eigen::VectorXd sol = Eigen::VectorXd::Zero(std::max(free, 1));
  if (free > 0) {
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
    qr.setThreshold(1e-10);
    rank = static_cast<int>(qr.rank());
    sol = qr.solve(rhs);
  }
  for (std::size_t v = 0; v < V; ++v) {
    const auto a = anchor_of(o.anchor_m_over_k_s2, v);
    c[v] = a ? *a : sol(column[v]);
  }
  r = statistics(obj, obj.profiles(c));
  r.m_over_k_s2 = c;
  for (double x : c) r.sprung.push_back({x, 1.0});
  r.design_rank = rank;
  r.evaluations = 0;
  r.stop_reason = rank == free ? "least squares, full rank" : "least squares, RANK DEFICIENT";
  return r;
}

// ---------------------------------------------------------------- sprung mass, paper CE
ConsensusResult sprung_cross_entropy(const FleetObjective& obj, const ConsensusOptions& o) {
  const FleetData& d = obj.data();
  const std::size_t V = d.vehicle_count();
  CrossEntropyOptions ce = o.cross_entropy;
  ce.initial_mean.resize(2 * V), ce.initial_std.resize(2 * V), ce.lower.resize(2 * V), ce.upper.resize(2 * V);
  for (std::size_t v = 0; v < V; ++v) {
    const auto i = static_cast<Eigen::Index>(2 * v);
    ce.initial_mean.segment<2>(i) << o.sprung_initial.m_kg, o.sprung_initial.k_N_per_m;
    ce.initial_std.segment<2>(i) << o.sprung_initial_std.m_kg, o.sprung_initial_std.k_N_per_m;
    ce.lower.segment<2>(i) << o.sprung_lower.m_kg, o.sprung_lower.k_N_per_m;
    ce.upper.segment<2>(i) << o.sprung_upper.m_kg, o.sprung_upper.k_N_per_m;
    if (auto a = anchor_of(o.anchor_m_over_k_s2, v)) {  // fixed: (a k0, k0)
      ce.initial_mean(i) = *a * o.sprung_initial.k_N_per_m;
      ce.initial_std(i) = ce.initial_std(i + 1) = 0.0;
      ce.initial_mean(i + 1) = o.sprung_initial.k_N_per_m;
      ce.lower(i) = std::min(ce.lower(i), ce.initial_mean(i));
      ce.upper(i) = std::max(ce.upper(i), ce.initial_mean(i));
    }
  }
  std::vector<double> c;
  const BatchObjective f = [&](const Eigen::MatrixXd& x, Eigen::VectorXd& cost) {
    c.resize(static_cast<std::size_t>(x.cols()) * V);
    for (Eigen::Index t = 0; t < x.cols(); ++t)
      for (std::size_t v = 0; v < V; ++v)
        c[static_cast<std::size_t>(t) * V + v] = x(2 * v, t) / x(2 * v + 1, t);
    obj.evaluate(c, std::span<double>(cost.data(), static_cast<std::size_t>(cost.size())));
  };
  const CrossEntropyResult res = cross_entropy_minimize(f, ce, o.progress);
  std::vector<double> best(V);
  std::vector<SprungMassParameters> sp(V);
  for (std::size_t v = 0; v < V; ++v) {
    sp[v] = {res.best_point(2 * v), res.best_point(2 * v + 1)};
    best[v] = sp[v].m_over_k_s2();
  }
  ConsensusResult r = statistics(obj, obj.profiles(best));
  r.m_over_k_s2 = best;
  r.sprung = sp;
  r.generations = res.generations;
  r.evaluations = res.evaluations;
  r.stop_reason = std::string("cross-entropy: ") + std::string(to_string(res.stop_reason));
  return r;
}

// ---------------------------------------------------------------- half-car, paper CE
ConsensusResult half_car_cross_entropy(const FleetObjective& obj, const ConsensusOptions& o) {
  const FleetData& d = obj.data();
  const std::size_t V = d.vehicle_count();
  constexpr std::size_t D = kHalfCarParameterCount;
  CrossEntropyOptions ce = o.cross_entropy;
  const auto n = static_cast<Eigen::Index>(D * V);
  ce.initial_mean.resize(n), ce.initial_std.resize(n), ce.lower.resize(n), ce.upper.resize(n);
  const auto init = to_array(o.half_car_initial);
  for (std::size_t v = 0; v < V; ++v) {
    const auto anchor = anchor_of(o.anchor_half_car, v);
    const auto fixed = anchor ? to_array(*anchor) : init;
    for (std::size_t i = 0; i < D; ++i) {
      const auto k = static_cast<Eigen::Index>(v * D + i);
      const bool lever = i >= 10;
      ce.initial_mean(k) = fixed[i];
      ce.initial_std(k) = anchor ? 0.0 : (lever ? 0.25 : o.half_car_relative_std) * init[i];
      ce.lower(k) = std::min(fixed[i], (lever ? 0.25 : o.half_car_lower_factor) * init[i]);
      ce.upper(k) = std::max(fixed[i], (lever ? 1.75 : o.half_car_upper_factor) * init[i]);
    }
  }
  std::vector<HalfCarParameters> params;
  const BatchObjective f = [&](const Eigen::MatrixXd& x, Eigen::VectorXd& cost) {
    params.resize(static_cast<std::size_t>(x.cols()) * V);
    std::array<double, D> a;
    for (Eigen::Index t = 0; t < x.cols(); ++t)
      for (std::size_t v = 0; v < V; ++v) {
        for (std::size_t i = 0; i < D; ++i) a[i] = x(static_cast<Eigen::Index>(v * D + i), t);
        params[static_cast<std::size_t>(t) * V + v] = half_car_from_array(a);
      }
    obj.evaluate(params, std::span<double>(cost.data(), static_cast<std::size_t>(cost.size())));
  };
  const CrossEntropyResult res = cross_entropy_minimize(f, ce, o.progress);
  std::vector<HalfCarParameters> best(V);
  for (std::size_t v = 0; v < V; ++v) {
    std::array<double, D> a;
    for (std::size_t i = 0; i < D; ++i) a[i] = res.best_point(static_cast<Eigen::Index>(v * D + i));
    best[v] = half_car_from_array(a);
  }
  ConsensusResult r = statistics(obj, obj.profiles(best));
  r.half_car = best;
  r.generations = res.generations;
  r.evaluations = res.evaluations;
  r.stop_reason = std::string("cross-entropy: ") + std::string(to_string(res.stop_reason));
  return r;
}

// ---------------------------------------------------------------- half-car, improved
struct GroupMap {
  const FleetData* d;
  std::vector<double> L;
  double ms;
  std::vector<int> slot;  // vehicle -> free index or -1
  std::vector<HalfCarParameters> fixed;
  int free = 0;
  int stride = NG;  // entries per free vehicle in x: the groups, then (LM with shifts) the shift

  void to_params(const double* x, HalfCarParameters* out) const {
    for (std::size_t v = 0; v < slot.size(); ++v)
      out[v] = slot[v] < 0 ? fixed[v]
                           : half_car_from_groups(Eigen::Map<const Eigen::VectorXd>(x + stride * slot[v], NG), L[v], ms);
  }
};

// Each vehicle's two profiles per pass (columns 2 p, 2 p + 1) moved by its shift.
void shift_profiles(const FleetData& d, std::span<const double> shift_m, Eigen::MatrixXd& profiles) {
  if (shift_m.empty()) return;
  for (std::size_t pi = 0; pi < d.passes.size(); ++pi) {
    const double sh = shift_m[d.passes[pi].vehicle];
    if (sh == 0.0) continue;
    for (const auto c : {2 * pi, 2 * pi + 1}) {
      const auto col = static_cast<Eigen::Index>(c);
      profiles.col(col) = shifted_on_grid(profiles.col(col), d.spacing_m, sh);
    }
  }
}

// Levenberg-Marquardt on the spread residuals E = R - mean(R) (G x P, R detrended).
// With D_p = dR_p / dtheta_w for the profiles p of vehicle w (forward differences) and
// M_w = sum_{p in w} D_p, the residual Jacobian is dE_p/dtheta_w = [p in w] D_p - M_w / P, so
//   J^T J (w, w') = [w = w'] sum_{p in w} D_p^T D_p - M_w^T M_w' / P
//   J^T E (w)     = sum_{p in w} D_p^T E_p          (since sum_p E_p = 0)
// assembled in O(P G NG^2 + V^2 G NG^2) without forming the (P G) x (NG V) Jacobian.
struct LmOutcome {
  Eigen::VectorXd x;
  double cost = 0.0;  // the minimised cost at x (penalty included)
  int iterations = 0;
  long long evaluations = 0;
  std::string stop;
};

// The plausibility penalty (ConsensusOptions::plausibility_weight): its weight (0: off) and
// ranges, and for one vehicle's groups the residuals sqrt(weight) x plausibility_excess
// with their Jacobian by forward differences.
struct Plausibility {
  double weight = 0.0;
  PlausibleHalfCarRanges ranges{};
};

struct PlausibilityTerm {
  Eigen::Matrix<double, kPlausibilityFigures, 1> r;
  Eigen::Matrix<double, kPlausibilityFigures, NG> J;
};

Eigen::Matrix<double, kPlausibilityFigures, 1> plausibility_residuals(const Eigen::Ref<const Eigen::VectorXd>& groups,
                                                                      double L, double ms, const Plausibility& pl) {
  const auto e = plausibility_excess(half_car_from_groups(groups, L, ms), pl.ranges);
  return std::sqrt(pl.weight) * Eigen::Map<const Eigen::Matrix<double, kPlausibilityFigures, 1>>(e.data());
}

PlausibilityTerm plausibility_term(const Eigen::Matrix<double, NG, 1>& groups, double L, double ms,
                                   const Plausibility& pl) {
  PlausibilityTerm t;
  t.r = plausibility_residuals(groups, L, ms, pl);
  const double h = 1e-6;
  for (int i = 0; i < NG; ++i) {
    Eigen::Matrix<double, NG, 1> g = groups;
    g(i) += h;
    t.J.col(i) = (plausibility_residuals(g, L, ms, pl) - t.r) / h;
  }
  return t;
}

// With shifts (map.stride = NG + 1) each free vehicle's block has one more unknown, its
// shift s_v: dR_p / ds_v = d/ds r_p(x + s) for its passes, by a difference of the shifted
// profile (the cubic interpolant is C1), entering J^T J and J^T E like a group.
//
// With a noise twin (noise_twin.h) the minimised ratio is (S - S_n) / (N - N_n), S_n and N_n
// the twin's spread and mean power under the same parameters and shifts: the spread the
// sensor noise alone would make is not counted as disagreement. The gradient takes the
// twin's terms (J_n^T E_n, M_n^T mean_n) off the data's; the curvature stays the data's
// Gauss-Newton J^T J (positive definite; the step is accepted on the cost itself). The
// differences are floored at 5 % of S and 50 % of N so that a noise floor read too high
// cannot make the cost negative.
LmOutcome levenberg_marquardt(const FleetObjective& obj, const FleetObjective* twin, const GroupMap& map,
                              Eigen::VectorXd x, int max_iter, bool normalised, double max_shift_m,
                              const Plausibility& plausible) {
  const FleetData& d = obj.data();
  const std::size_t V = d.vehicle_count(), Gs = d.grid_size;
  const auto G = static_cast<Eigen::Index>(Gs);
  const auto P = static_cast<double>(d.profile_count());
  const int NB = map.stride;
  const bool shifts = NB > NG;
  const int n = map.free * NB;
  const bool gauge = shifts && map.free == static_cast<int>(V);  // no anchor: hold the mean shift at 0
  std::vector<double> passes_of(V, 0.0);
  for (const auto& p : d.passes) passes_of[p.vehicle] += 1.0;
  std::vector<HalfCarParameters> params(V);
  std::vector<double> shift(V, 0.0);
  const auto shifts_of = [&](const Eigen::VectorXd& th) {
    for (std::size_t v = 0; v < V; ++v) shift[v] = shifts && map.slot[v] >= 0 ? th(NB * map.slot[v] + NG) : 0.0;
  };
  LmOutcome out;
  // Minimises J = S / (P N), N = |mean|^2 (the normalised objective, so noise cannot
  // pull the profiles towards zero): gradient (J^T E - (S / N) M^T mean / P) / (P N),
  // Gauss-Newton curvature of S as the model; a step is accepted when J decreases.
  // F = S + P sum_v |plausibility residuals of v|^2: the penalty in units of P J (S / N,
  // the ratio minimised below), so a figure e^0.2 outside its range costs as much as a
  // disagreement J of 0.04 x weight.
  const auto penalty = [&](const Eigen::VectorXd& th) {
    if (!(plausible.weight > 0)) return 0.0;
    double sum = 0.0;
    for (std::size_t v = 0; v < V; ++v)
      if (map.slot[v] >= 0)
        sum += plausibility_residuals(th.segment<NG>(NB * map.slot[v]), map.L[v], map.ms, plausible).squaredNorm();
    return P * sum;
  };
  // With compared bands (FleetObjectiveOptions::band_edges_m) everything below is per band
  // b, J = sum_b w_b S_b with w_b = 1 / (B N_b): a linear filter commutes with the spread,
  // so band b's residuals and derivatives are the band-pass of the whole ones.
  const std::size_t B = obj.band_count();
  const auto in_band = [&](const Eigen::MatrixXd& x, std::size_t b, Eigen::MatrixXd& tmp) -> const Eigen::MatrixXd& {
    if (!obj.splits_bands()) return x;
    tmp = obj.compared_band(x, b);
    return tmp;
  };
  // Spread residuals of one objective at th per band (E_b = R_b - mean_b); S_b = |E_b|^2.
  const auto spread = [&](const FleetObjective& o, std::vector<Eigen::MatrixXd>& E, std::vector<Eigen::VectorXd>& mu,
                          std::vector<double>& S) {
    Eigen::MatrixXd R = o.profiles(params);
    if (shifts) shift_profiles(d, shift, R);
    o.detrend_columns(R);
    ++out.evaluations;
    E.resize(B), mu.resize(B), S.resize(B);
    for (std::size_t b = 0; b < B; ++b) {
      E[b] = o.splits_bands() ? o.compared_band(R, b) : std::move(R);
      mu[b] = E[b].rowwise().mean();
      E[b].colwise() -= mu[b];
      S[b] = E[b].squaredNorm();
    }
  };
  struct Residuals {
    std::vector<Eigen::MatrixXd> E, En;      // data and twin spread residuals per band
    std::vector<Eigen::VectorXd> mean, mean_n;
    // Per band: w_b = 1 / (B N_b) with N_b the normaliser in use (max(N - N_n, N / 2), or 1),
    // and ratio_b = S_b / N_b (S_b net of the twin's).
    std::vector<double> w, ratio;
    void swap(Residuals& o) {
      E.swap(o.E), En.swap(o.En), mean.swap(o.mean), mean_n.swap(o.mean_n), w.swap(o.w), ratio.swap(o.ratio);
    }
  };
  std::vector<double> Sd, Sn;
  auto residual = [&](const Eigen::VectorXd& th, Residuals& r) {
    map.to_params(th.data(), params.data());
    shifts_of(th);
    spread(obj, r.E, r.mean, Sd);
    if (twin) spread(*twin, r.En, r.mean_n, Sn);
    r.w.assign(B, 0.0), r.ratio.assign(B, 0.0);
    double cost = 0.0;
    for (std::size_t b = 0; b < B; ++b) {
      double Sv = Sd[b], Nv = r.mean[b].squaredNorm();
      if (twin) {
        Sv = std::max(Sv - Sn[b], 0.05 * Sv);
        Nv = std::max(Nv - r.mean_n[b].squaredNorm(), 0.5 * Nv);
      }
      const double N = normalised ? Nv : 1.0;
      r.w[b] = 1.0 / (static_cast<double>(B) * N);
      r.ratio[b] = Sv / N;
      cost += Sv * r.w[b];
    }
    return cost + penalty(th);
  };
  Residuals cur, trial;
  double S = residual(x, cur);
  double lambda = 1e-3;
  const double h = 1e-6, h_shift = 1e-4;
  std::vector<double> bf(Gs * FleetObjective::kLanes), br(Gs * FleetObjective::kLanes);
  Eigen::MatrixXd A(n, n);
  Eigen::VectorXd g(n);
  std::vector<Eigen::MatrixXd> M(V), Mn(V), Mb(V);
  Eigen::MatrixXd band_tmp, band_tmp_n;
  // The two profiles' derivatives of pass pi (Dax, G x NB each, detrended) by forward
  // differences of the lanes (0 = base, 1..NG = perturbed groups, in blocks of kLanes).
  std::array<HalfCarParameters, NG + 1> lanes;
  std::array<Eigen::MatrixXd, 2> Dax{Eigen::MatrixXd(G, NB), Eigen::MatrixXd(G, NB)};
  const auto pass_derivatives = [&](const FleetObjective& o, std::size_t pi, double sh) {
    Eigen::MatrixXd base(G, 2);
    constexpr int K = FleetObjective::kLanes;
    for (int b0 = 0; b0 < NG + 1; b0 += K) {
      const int nl = std::min(K, NG + 1 - b0);
      o.pass_profiles(pi, std::span<const HalfCarParameters>(lanes.data() + b0, static_cast<std::size_t>(nl)),
                      bf.data(), br.data());
      out.evaluations += nl;
      for (int l = 0; l < nl; ++l) {
        const int lane = b0 + l;
        for (int axle = 0; axle < 2; ++axle) {
          const double* src = axle == 0 ? bf.data() : br.data();
          Eigen::VectorXd col(G);
          for (Eigen::Index j = 0; j < G; ++j) col(j) = src[static_cast<std::size_t>(j) * K + l];
          if (lane == 0)
            base.col(axle) = col;
          else
            Dax[axle].col(lane - 1) = col;
        }
      }
    }
    for (int axle = 0; axle < 2; ++axle) {
      auto& D = Dax[axle];
      if (shifts) {
        const Eigen::VectorXd b = base.col(axle);
        base.col(axle) = shifted_on_grid(b, d.spacing_m, sh);
        for (int i = 0; i < NG; ++i) D.col(i) = shifted_on_grid(D.col(i), d.spacing_m, sh);
        D.col(NG) = (shifted_on_grid(b, d.spacing_m, sh + h_shift) - base.col(axle)) / h_shift;
      }
      D.leftCols(NG).colwise() -= base.col(axle);
      D.leftCols(NG) /= h;
      o.detrend_columns(D);
    }
  };
  out.stop = "max iterations";
  for (int it = 0; it < max_iter; ++it) {
    out.iterations = it + 1;
    A.setZero();
    g.setZero();
    map.to_params(x.data(), params.data());
    shifts_of(x);
    for (std::size_t v = 0; v < V; ++v) {
      const int s = map.slot[v];
      if (s < 0) continue;
      M[v] = Eigen::MatrixXd::Zero(G, NB);
      if (twin) Mn[v] = Eigen::MatrixXd::Zero(G, NB);
      lanes[0] = params[v];
      for (int i = 0; i < NG; ++i) {
        Eigen::Matrix<double, NG, 1> gr = x.segment<NG>(NB * s);
        gr(i) += h;
        lanes[i + 1] = half_car_from_groups(gr, map.L[v], map.ms);
      }
      for (std::size_t pi = 0; pi < d.passes.size(); ++pi) {
        if (d.passes[pi].vehicle != v) continue;
        pass_derivatives(obj, pi, shift[v]);
        for (int axle = 0; axle < 2; ++axle) {
          const auto col = static_cast<Eigen::Index>(2 * pi + axle);
          for (std::size_t b = 0; b < B; ++b) {
            const Eigen::MatrixXd& D = in_band(Dax[axle], b, band_tmp);
            A.block(NB * s, NB * s, NB, NB) += cur.w[b] * (D.transpose() * D);
            g.segment(NB * s, NB) += cur.w[b] * (D.transpose() * cur.E[b].col(col));
          }
          M[v] += Dax[axle];
        }
        if (!twin) continue;
        pass_derivatives(*twin, pi, shift[v]);
        for (int axle = 0; axle < 2; ++axle) {
          const auto col = static_cast<Eigen::Index>(2 * pi + axle);
          for (std::size_t b = 0; b < B; ++b)
            g.segment(NB * s, NB) -= cur.w[b] * (in_band(Dax[axle], b, band_tmp).transpose() * cur.En[b].col(col));
          Mn[v] += Dax[axle];
        }
      }
    }
    for (std::size_t b = 0; b < B; ++b) {
      for (std::size_t v = 0; v < V; ++v)
        if (map.slot[v] >= 0) Mb[v] = in_band(M[v], b, band_tmp);
      for (std::size_t v = 0; v < V; ++v) {
        if (map.slot[v] < 0) continue;
        for (std::size_t w = 0; w < V; ++w) {
          if (map.slot[w] < 0) continue;
          A.block(NB * map.slot[v], NB * map.slot[w], NB, NB) -= cur.w[b] * (Mb[v].transpose() * Mb[w]) / P;
        }
      }
      if (!normalised) continue;
      // w_b S_b / N_b: g <- g - w_b (S_b / N_b) M_b^T mean_b / P (and the twin's off it)
      for (std::size_t v = 0; v < V; ++v) {
        if (map.slot[v] < 0) continue;
        Eigen::VectorXd dN = Mb[v].transpose() * cur.mean[b];
        if (twin) dN -= in_band(Mn[v], b, band_tmp_n).transpose() * cur.mean_n[b];
        g.segment(NB * map.slot[v], NB) -= cur.w[b] * cur.ratio[b] * dN / P;
      }
    }
    if (plausible.weight > 0) {
      for (std::size_t v = 0; v < V; ++v) {
        const int sl = map.slot[v];
        if (sl < 0) continue;
        const PlausibilityTerm t = plausibility_term(x.segment<NG>(NB * sl), map.L[v], map.ms, plausible);
        A.block<NG, NG>(NB * sl, NB * sl) += P * t.J.transpose() * t.J;
        g.segment<NG>(NB * sl) += P * t.J.transpose() * t.r;
      }
    }
    bool accepted = false;
    for (int tries = 0; tries < 12 && !accepted; ++tries) {
      Eigen::MatrixXd Ad = A;
      Ad.diagonal() += lambda * (A.diagonal().array() + 1e-12 * A.diagonal().maxCoeff()).matrix();
      const Eigen::VectorXd step = Ad.ldlt().solve(-g);
      Eigen::VectorXd xt = x + step;
      for (int v = 0; v < map.free; ++v) xt(NB * v + NG - 1) = std::clamp(xt(NB * v + NG - 1), 0.05, 0.95);
      if (shifts) {
        double mean_shift = 0.0, weight = 0.0;
        for (std::size_t v = 0; v < V; ++v)
          if (map.slot[v] >= 0) {
            double& sv = xt(NB * map.slot[v] + NG);
            sv = std::clamp(sv, -max_shift_m, max_shift_m);
            mean_shift += passes_of[v] * sv, weight += passes_of[v];
          }
        if (gauge && weight > 0)
          for (int v = 0; v < map.free; ++v) xt(NB * v + NG) -= mean_shift / weight;
      }
      const double St = residual(xt, trial);
      if (std::isfinite(St) && St < S) {
        const double rel = (S - St) / S;
        x = xt, cur.swap(trial), S = St;
        lambda = std::max(lambda / 3.0, 1e-9);
        accepted = true;
        if (rel < 1e-10 || step.norm() < 1e-10) {
          out.stop = "converged (relative decrease)";
          out.x = x;
          out.cost = S;
          return out;
        }
      } else {
        lambda *= 4.0;
      }
    }
    if (!accepted) {
      out.stop = "converged (no descent step)";
      break;
    }
  }
  out.x = x;
  out.cost = S;
  return out;
}

}  // namespace

double noise_corrected_objective(const FleetObjective& obj, const FleetObjective& twin, const Eigen::MatrixXd& profiles,
                                 const Eigen::MatrixXd& twin_profiles) {
  // Per compared band (FleetObjectiveOptions::band_edges_m): spread and mean power.
  const auto spread_and_power = [&](const FleetObjective& o, const Eigen::MatrixXd& R) {
    std::vector<std::pair<double, double>> out;
    for (std::size_t b = 0; b < o.band_count(); ++b) {
      Eigen::MatrixXd Rb = o.compared_band(R, b);
      const Eigen::VectorXd mean = Rb.rowwise().mean();
      Rb.colwise() -= mean;
      out.emplace_back(Rb.squaredNorm(), mean.squaredNorm());
    }
    return out;
  };
  const auto data = spread_and_power(obj, profiles), noise = spread_and_power(twin, twin_profiles);
  const double P = static_cast<double>(obj.data().profile_count());
  double cost = 0.0;
  for (std::size_t b = 0; b < data.size(); ++b) {
    const auto [S, N] = data[b];
    const auto [Sn, Nn] = noise[b];
    const double denominator = obj.options().normalise ? P * std::max(N - Nn, 0.5 * N)
                                                       : P * static_cast<double>(obj.data().grid_size);
    cost += std::max(S - Sn, 0.05 * S) / denominator / static_cast<double>(data.size());
  }
  return cost;
}

double noise_corrected_objective(const FleetObjective& obj, const FleetObjective& twin,
                                 std::span<const HalfCarParameters> params, std::span<const double> shift_m) {
  const auto detrended = [&](const FleetObjective& o) {
    Eigen::MatrixXd R = o.profiles(params);
    shift_profiles(o.data(), shift_m, R);
    o.detrend_columns(R);
    return R;
  };
  return noise_corrected_objective(obj, twin, detrended(obj), detrended(twin));
}

namespace {

ConsensusResult half_car_improved(const FleetObjective& obj, const FleetObjective* twin, const ConsensusOptions& o) {
  const FleetData& d = obj.data();
  const std::size_t V = d.vehicle_count();
  GroupMap map{&d, wheelbases(d), o.reference_ms_kg > 0 ? o.reference_ms_kg : o.half_car_initial.ms_kg, {}, {}, 0};
  map.slot.assign(V, -1);
  map.fixed.resize(V);
  for (std::size_t v = 0; v < V; ++v) {
    if (auto a = anchor_of(o.anchor_half_car, v))
      map.fixed[v] = *a;
    else
      map.slot[v] = map.free++;
  }
  std::vector<HalfCarParameters> best(V);
  if (map.free == 0) {
    map.to_params(nullptr, best.data());
    return evaluate_consensus(obj, best);
  }
  const int n = map.free * NG;
  const auto g0 = half_car_groups(o.half_car_initial);
  Eigen::VectorXd x(n);
  for (int s = 0; s < map.free; ++s) x.segment<NG>(NG * s) = g0;
  // the initial D1 / L from the initial lever arms; the wheelbase is the measured one
  int generations = 0;
  long long evaluations = 0;
  if (!o.half_car_start_templates.empty()) {
    // Per-vehicle start (ConsensusOptions::half_car_start_templates): a car's ratios are
    // far from a truck's, and a local refine from the wrong kind ends in a local minimum.
    std::vector<HalfCarParameters> params(V);
    const auto cost_at = [&](const Eigen::VectorXd& t) {
      map.to_params(t.data(), params.data());
      ++evaluations;
      return twin ? noise_corrected_objective(obj, *twin, params) : obj(params);
    };
    double best_cost = cost_at(x);
    for (int s = 0; s < map.free; ++s) {
      Eigen::VectorXd best_x = x;
      for (const HalfCarParameters& t : o.half_car_start_templates) {
        Eigen::VectorXd trial = x;
        trial.segment<NG>(NG * s) = half_car_groups(t);
        const double c = cost_at(trial);
        if (std::isfinite(c) && c < best_cost) best_cost = c, best_x = trial;
      }
      x = best_x;
    }
  }
  // Given starts (a search continued from an earlier band) replace the templates' choice.
  for (std::size_t v = 0; v < V; ++v)
    if (auto start = anchor_of(o.half_car_start, v); start && map.slot[v] >= 0)
      x.segment<NG>(NG * map.slot[v]) = half_car_groups(*start);
  std::string stop;
  if (o.improved_ce_generations > 0) {
    CrossEntropyOptions ce = o.cross_entropy;
    ce.population = o.improved_ce_population;
    ce.max_generations = o.improved_ce_generations;
    ce.initial_mean = x;
    ce.initial_std = Eigen::VectorXd::Constant(n, o.improved_log_std);
    ce.lower = x.array() - o.improved_log_halfwidth;
    ce.upper = x.array() + o.improved_log_halfwidth;
    for (int s = 0; s < map.free; ++s) {
      ce.initial_std(NG * s + NG - 1) = 0.1;
      ce.lower(NG * s + NG - 1) = 0.1, ce.upper(NG * s + NG - 1) = 0.9;
    }
    std::vector<HalfCarParameters> params;
    const BatchObjective f = [&](const Eigen::MatrixXd& t, Eigen::VectorXd& cost) {
      params.resize(static_cast<std::size_t>(t.cols()) * V);
      for (Eigen::Index j = 0; j < t.cols(); ++j) map.to_params(t.col(j).data(), params.data() + j * V);
      obj.evaluate(params, std::span<double>(cost.data(), static_cast<std::size_t>(cost.size())));
    };
    const auto res = cross_entropy_minimize(f, ce, o.progress);
    x = res.best_point;
    generations = res.generations;
    evaluations += res.evaluations;
    stop = "cross-entropy: " + std::string(to_string(res.stop_reason)) + "; ";
  }
  int iterations = 0;
  std::vector<double> shift(V, 0.0);
  bool alternative_run = false, alternative_kept = false, wheel_restart_kept = false;
  double alternative_ratio = std::numeric_limits<double>::quiet_NaN();
  if (o.refine == HalfCarRefine::LevenbergMarquardt) {
    GroupMap lm_map = map;
    lm_map.stride = o.search_vehicle_shift ? NG + 1 : NG;
    Eigen::VectorXd xl = Eigen::VectorXd::Zero(map.free * lm_map.stride);
    for (int s = 0; s < map.free; ++s) xl.segment<NG>(lm_map.stride * s) = x.segment<NG>(NG * s);
    const auto run_lm = [&](const Eigen::VectorXd& start, int max_iterations) {
      return levenberg_marquardt(obj, twin, lm_map, start, max_iterations, o.objective.normalise,
                                 o.max_vehicle_shift_m, {o.plausibility_weight, o.plausible_ranges});
    };
    // x with every free vehicle that has a second start (ConsensusOptions::
    // half_car_alternative_start) put at it; false when none has.
    const auto at_alternative_starts = [&](Eigen::VectorXd& xs) {
      bool any = false;
      for (std::size_t v = 0; v < V; ++v)
        if (auto a = anchor_of(o.half_car_alternative_start, v); a && map.slot[v] >= 0) {
          xs.segment<NG>(lm_map.stride * map.slot[v]) = half_car_groups(*a);
          any = true;
        }
      return any;
    };
    auto lm = run_lm(xl, o.refine_max_iterations);
    // A second start: the end of lower cost.
    Eigen::VectorXd xa = xl;
    if (at_alternative_starts(xa)) {
      auto lma = run_lm(xa, o.refine_max_iterations);
      alternative_run = true;
      if (std::isfinite(lma.cost) && !(lma.cost >= lm.cost)) {
        alternative_kept = true;
        lma.evaluations += lm.evaluations;
        lma.iterations += lm.iterations;
        lma.stop = "alternative start kept (" + std::to_string(lma.cost) + " < " + std::to_string(lm.cost) + "): " + lma.stop;
        lm = std::move(lma);
      } else {
        lm.iterations += lma.iterations;
        lm.evaluations += lma.evaluations;
        lm.stop = "first start kept (" + std::to_string(lm.cost) + " <= " + std::to_string(lma.cost) + "): " + lm.stop;
      }
    }
    if (o.half_car_wheel_restart) {
      // The wheel groups back at the start, the body as found: the LM can trade a wheel
      // error for a body error on the way, and end where both are wrong (D40).
      // Indices into half_car_groups: ln(mu1/ms), ln(mu2/ms), ln(Kt1/ms), ln(Kt2/ms).
      constexpr std::array<int, 4> kWheelGroups{1, 2, 7, 8};
      Eigen::VectorXd xr = lm.x;
      for (int s = 0; s < map.free; ++s)
        for (const int i : kWheelGroups) xr(lm_map.stride * s + i) = xl(lm_map.stride * s + i);
      auto lmr = run_lm(xr, o.refine_max_iterations);
      lm.iterations += lmr.iterations;
      lm.evaluations += lmr.evaluations;
      if (std::isfinite(lmr.cost) && lmr.cost < lm.cost) {
        wheel_restart_kept = true;
        lm.stop = "wheel restart kept (" + std::to_string(lmr.cost) + " < " + std::to_string(lm.cost) + "): " + lmr.stop;
        lm.x = std::move(lmr.x);
        lm.cost = lmr.cost;
      }
    }
    if (alternative_run) {
      Eigen::VectorXd at_starts = lm.x;
      at_alternative_starts(at_starts);
      alternative_ratio = run_lm(at_starts, 0).cost / lm.cost;
    }
    for (int s = 0; s < map.free; ++s) x.segment<NG>(NG * s) = lm.x.segment<NG>(lm_map.stride * s);
    if (o.search_vehicle_shift)
      for (std::size_t v = 0; v < V; ++v)
        if (map.slot[v] >= 0) shift[v] = lm.x(lm_map.stride * map.slot[v] + NG);
    iterations = lm.iterations;
    evaluations += lm.evaluations;
    stop += "levenberg-marquardt: " + lm.stop;
  } else if (o.refine == HalfCarRefine::NelderMead) {
    NelderMeadOptions nm = o.nelder_mead;
    if (nm.initial_step.size() == 0) nm.initial_step = Eigen::VectorXd::Constant(n, 0.05);
    std::vector<HalfCarParameters> params(V);
    const TrialObjective f = [&](const Eigen::VectorXd& t) {
      map.to_params(t.data(), params.data());
      return obj(params);
    };
    const auto res = nelder_mead_minimize(f, x, nm);
    x = res.x;
    iterations = res.iterations;
    evaluations += res.evaluations;
    stop += "nelder-mead: " + std::string(to_string(res.stop_reason));
  }
  map.to_params(x.data(), best.data());
  ConsensusResult r = evaluate_consensus(obj, best, shift);
  r.alternative_start_run = alternative_run;
  r.alternative_start_kept = alternative_kept;
  r.alternative_start_cost_ratio = alternative_ratio;
  r.wheel_restart_kept = wheel_restart_kept;
  r.generations = generations;
  r.evaluations = evaluations;
  r.refine_iterations = iterations;
  r.stop_reason = stop;
  return r;
}

}  // namespace

Eigen::Matrix<double, kHalfCarGroupCount, 1> half_car_groups(const HalfCarParameters& p) {
  Eigen::Matrix<double, NG, 1> g;
  const double ms = p.ms_kg;
  g << std::log(p.Is_kgm2 / ms), std::log(p.mu1_kg / ms), std::log(p.mu2_kg / ms), std::log(p.Ks1_N_per_m / ms),
      std::log(p.Ks2_N_per_m / ms), std::log(p.Cs1_Ns_per_m / ms), std::log(p.Cs2_Ns_per_m / ms),
      std::log(p.Kt1_N_per_m / ms), std::log(p.Kt2_N_per_m / ms), p.D1_m / p.wheelbase_m();
  return g;
}

HalfCarParameters half_car_from_groups(const Eigen::Ref<const Eigen::VectorXd>& g, double L, double ms) {
  HalfCarParameters p;
  p.ms_kg = ms;
  p.Is_kgm2 = ms * std::exp(g(0));
  p.mu1_kg = ms * std::exp(g(1));
  p.mu2_kg = ms * std::exp(g(2));
  p.Ks1_N_per_m = ms * std::exp(g(3));
  p.Ks2_N_per_m = ms * std::exp(g(4));
  p.Cs1_Ns_per_m = ms * std::exp(g(5));
  p.Cs2_Ns_per_m = ms * std::exp(g(6));
  p.Kt1_N_per_m = ms * std::exp(g(7));
  p.Kt2_N_per_m = ms * std::exp(g(8));
  p.D1_m = L * g(9);
  p.D2_m = L - p.D1_m;
  return p;
}

Eigen::VectorXd shifted_on_grid(const Eigen::Ref<const Eigen::VectorXd>& y, double spacing_m, double shift_m) {
  const Eigen::Index n = y.size();
  Eigen::VectorXd out(n);
  if (n == 0) return out;
  const auto at = [&](Eigen::Index i) { return y(std::clamp<Eigen::Index>(i, 0, n - 1)); };
  const double steps = shift_m / spacing_m;
  const auto whole = static_cast<Eigen::Index>(std::floor(steps));
  const double t = steps - static_cast<double>(whole);
  // Catmull-Rom weights of y[i-1], y[i], y[i+1], y[i+2] at fraction t
  const double t2 = t * t, t3 = t2 * t;
  const double w0 = 0.5 * (-t3 + 2 * t2 - t), w1 = 0.5 * (3 * t3 - 5 * t2 + 2), w2 = 0.5 * (-3 * t3 + 4 * t2 + t),
               w3 = 0.5 * (t3 - t2);
  for (Eigen::Index j = 0; j < n; ++j) {
    const Eigen::Index i = j + whole;
    out(j) = i < 0 ? y(0) : i >= n - 1 ? y(n - 1) : w0 * at(i - 1) + w1 * at(i) + w2 * at(i + 1) + w3 * at(i + 2);
  }
  return out;
}

ConsensusResult evaluate_consensus(const FleetObjective& obj, std::span<const HalfCarParameters> v,
                                   std::span<const double> shift_m) {
  const FleetData& d = obj.data();
  if (!shift_m.empty() && shift_m.size() != d.vehicle_count())
    throw std::invalid_argument("evaluate_consensus: one shift per vehicle needed");
  Eigen::MatrixXd profiles = obj.profiles(v);
  shift_profiles(d, shift_m, profiles);
  ConsensusResult r = statistics(obj, std::move(profiles));
  r.half_car.assign(v.begin(), v.end());
  r.vehicle_shift_m.assign(d.vehicle_count(), 0.0);
  if (!shift_m.empty()) r.vehicle_shift_m.assign(shift_m.begin(), shift_m.end());
  return r;
}

ConsensusResult evaluate_consensus(const FleetObjective& obj, std::span<const double> c) {
  ConsensusResult r = statistics(obj, obj.profiles(c));
  r.m_over_k_s2.assign(c.begin(), c.end());
  return r;
}

ConsensusResult solve_consensus(const FleetData& data, const ConsensusOptions& o, const FleetData* noise_twin) {
  const FleetObjective obj(data, o.objective);
  const bool hc = data.model == VehicleModel::half_car;
  if (o.mode == ConsensusMode::PaperCrossEntropy) return hc ? half_car_cross_entropy(obj, o) : sprung_cross_entropy(obj, o);
  if (!hc) return sprung_least_squares(obj, o);
  if (!noise_twin) return half_car_improved(obj, nullptr, o);
  if (noise_twin->grid_size != data.grid_size || noise_twin->passes.size() != data.passes.size() ||
      noise_twin->grid_start_m != data.grid_start_m)
    throw std::invalid_argument("solve_consensus: the noise twin's passes or grid differ from the data's");
  const FleetObjective twin(*noise_twin, o.objective);
  return half_car_improved(obj, &twin, o);
}

}  // namespace roadfleet
