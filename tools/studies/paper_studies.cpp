// paper_studies: reproduces the studies of Keenahan, Ren & O'Brien (2019) on synthetic
// data from the exact model, paper-faithful and improved side by side. Every paper number
// comes from config/paper/keenahan2019.yaml.
//
//   paper_studies table3  --out DIR   Table 2 fleet: m/k by paper CE and by least squares
//   paper_studies figure7 --out DIR   objective over the (m0, k0) grid, points A and B
//   paper_studies table5  --out DIR   Table 4 half-car fleet: parameter errors, band error, SVD
//   paper_studies noise   --out DIR   band / IRI error vs SNR and vs fleet size
#include <CLI/CLI.hpp>

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <memory>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>

#include "roadfleet/consensus/consensus.h"
#include "roadfleet/consensus/fleet_consensus.h"
#include "roadfleet/consensus/fleet_simulation.h"
#include "roadfleet/inverse/band_limit.h"
#include "roadfleet/inverse/drift_removal.h"
#include "roadfleet/paper/keenahan2019.h"
#include "roadfleet/road/tyre_patch.h"
#include "roadfleet/roughness/iri.h"
#include "roadfleet/signal/band_pass.h"

namespace fs = std::filesystem;
using namespace roadfleet;

namespace {

struct Common {
  std::string yaml = std::string(ROADFLEET_SOURCE_DIR) + "/config/paper/keenahan2019.yaml";
  Keenahan2019 paper;  ///< read from `yaml` once the command line is parsed
  fs::path out = "studies-out";
  unsigned threads = 1;
  std::uint64_t seed = 8;
  int population = 500;
  int generations = 300;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void plot(const fs::path& dir, const std::string& name, const std::string& script) {
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
    std::printf("gnuplot not found: %s.png not drawn\n", name.c_str());
    return;
  }
  const fs::path gp = dir / (name + ".gp");
  std::ofstream(gp) << "set terminal pngcairo size 1000,650\nset output '" << (dir / (name + ".png")).string()
                    << "'\nset datafile separator ','\nset key autotitle columnhead\n"
                    << script;
  const std::string cmd = "gnuplot '" + gp.string() + "'";
  if (std::system(cmd.c_str()) != 0) std::printf("gnuplot failed on %s\n", gp.string().c_str());
}

struct Sim {
  RoadProfile road;
  FleetData data;
  /// The same passes band-limited at v / 1.5 m, where the vehicle parameters are searched
  /// when there is sensor noise (consensus/fleet_consensus.h).
  FleetData calibration_data;
};

// The paper's road (its length recorded, after a 30 m lead-in) sampled at its dt; passes
// at 20, 21, 22 m/s in turn (the exact model, recorded mid-road).
Sim simulate(const Keenahan2019& paper, std::uint64_t road_seed, const std::vector<HalfCarParameters>* hc,
             const std::vector<SprungMassParameters>* sm, double snr, std::uint64_t noise_seed) {
  const double road_m = paper.road.length_m + 60.0;  // lead-in, record and margin
  Sim s{tyre_patch_filter(generate_iso8608_profile(paper.road.iso8608_class, road_m, 0.01, road_seed),
                          paper.road.tyre_patch_moving_average_m),
        {},
        {}};
  std::vector<FleetPassInput> passes;
  const std::size_t n = hc ? hc->size() : sm->size();
  for (std::size_t v = 0; v < n; ++v) {
    testing::PassSimulation ps;
    ps.dt_s = paper.newmark.dt_s;
    ps.recorded_m = paper.road.length_m;
    ps.speed_mps = 20.0 + static_cast<double>(v % 3);
    ps.snr = snr;
    ps.noise_seed = noise_seed * 1000 + v;
    passes.push_back(testing::simulate_pass(s.road, "veh-" + std::to_string(v + 1), hc ? &(*hc)[v] : nullptr,
                                            sm ? &(*sm)[v] : nullptr, ps));
  }
  FleetDataOptions o;
  if (std::isfinite(snr)) o.inverse.band_limit_cutoff_hz = band_limit_cutoff_hz(22.0);  // keep >= 1 m
  s.data = prepare_fleet_data(passes, o);
  FleetDataOptions calibration = o;
  calibration.inverse.band_limit_cutoff_hz = band_limit_cutoff_hz(22.0, kCalibrationShortestWavelength_m);
  s.calibration_data = prepare_fleet_data(passes, calibration);
  return s;
}

struct Accuracy {
  double band_error, iri_est, iri_true;
};

Accuracy accuracy(const Sim& s, const ConsensusResult& r) {
  const auto truth = testing::truth_on_grid(s.road, s.data);
  const auto grid = s.data.grid_m();
  return {band_error(r.consensus_m, remove_drift(truth, s.data.spacing_m), s.data.spacing_m),
          iri_m_per_km(grid, r.consensus_m), iri_m_per_km(grid, truth)};
}

void write_profiles(const fs::path& file, const Sim& s, const std::vector<std::pair<std::string, const ConsensusResult*>>& rs) {
  std::ofstream f(file);
  f << "chainage_m,truth_m";
  for (const auto& [name, r] : rs) f << "," << name << "_m," << name << "_spread_m";
  f << "\n";
  const auto truth = remove_drift(testing::truth_on_grid(s.road, s.data), s.data.spacing_m);
  const auto grid = s.data.grid_m();
  for (std::size_t j = 0; j < grid.size(); ++j) {
    f << grid[j] << "," << truth[j];
    for (const auto& [name, r] : rs) f << "," << r->consensus_m[j] << "," << r->spread_m[j];
    f << "\n";
  }
}

// One progress line on stderr, rewritten every generation: generation, best objective
// and the largest sampling std relative to the first generation's.
CrossEntropyCallback progress_line() {
  auto first_std = std::make_shared<Eigen::VectorXd>();
  return [first_std](const CrossEntropyProgress& p) {
    if (first_std->size() != p.std.size()) *first_std = p.std;
    const double rel = (p.std.array() / first_std->array().max(1e-300)).maxCoeff();
    std::fprintf(stderr, "\r  CE generation %4d  best J %.4e  max std/initial %.2e  injections %d   ", p.generation,
                 p.best_objective, rel, p.injections_used);
    std::fflush(stderr);
    return true;
  };
}

ConsensusOptions paper_ce(const Common& c) {
  ConsensusOptions o;
  o.progress = progress_line();
  o.mode = ConsensusMode::PaperCrossEntropy;
  o.objective.threads = c.threads;
  o.cross_entropy.elite_fraction = c.paper.cross_entropy_elite_fraction;
  o.cross_entropy.population = c.population;
  o.cross_entropy.max_generations = c.generations;
  o.cross_entropy.max_injections = 5;  // the paper: injection when converged (Botev & Kroese); no count given
  o.cross_entropy.std_tolerance = 1e-3;
  o.cross_entropy.seed = c.seed;
  return o;
}

// ---------------------------------------------------------------------------- table3
int table3(const Common& c) {
  const auto& truth = c.paper.table2.vehicles;
  const auto& paper_found = c.paper.table2.paper_found_m_over_k_s2;
  const Sim s = simulate(c.paper, c.seed, nullptr, &truth, INFINITY, 1);
  ConsensusOptions ce = paper_ce(c);
  ce.sprung_initial = c.paper.table2.initial_mean;
  auto t0 = std::chrono::steady_clock::now();
  const auto r_ce = solve_consensus(s.data, ce);
  const double t_ce = seconds_since(t0);
  std::fprintf(stderr, "\n");
  ConsensusOptions lsq;
  lsq.objective.threads = c.threads;
  t0 = std::chrono::steady_clock::now();
  const auto r_lsq = solve_consensus(s.data, lsq);
  const double t_lsq = seconds_since(t0);
  std::ofstream f(c.out / "table3.csv");
  f << "vehicle,m_kg,k_N_per_m,m_over_k_true,m_over_k_paper_table3,paper_error_pct,m_over_k_ce,ce_error_pct,"
       "m_over_k_lsq,lsq_error_pct\n";
  std::printf("Table 3: m/k (s^2) true | paper Table 3 | this CE | this LSQ (errors %%)\n");
  for (std::size_t v = 0; v < truth.size(); ++v) {
    const double t = truth[v].m_over_k_s2();
    auto e = [&](double x) { return 100 * (x / t - 1); };
    f << v + 1 << "," << truth[v].m_kg << "," << truth[v].k_N_per_m << "," << t << "," << paper_found[v] << ","
      << e(paper_found[v]) << "," << r_ce.m_over_k_s2[v] << "," << e(r_ce.m_over_k_s2[v]) << ","
      << r_lsq.m_over_k_s2[v] << "," << e(r_lsq.m_over_k_s2[v]) << "\n";
    std::printf("  %zu: %.5f | %.4f (%+.1f) | %.5f (%+.2f) | %.5f (%+.3f)\n", v + 1, t, paper_found[v],
                e(paper_found[v]), r_ce.m_over_k_s2[v], e(r_ce.m_over_k_s2[v]), r_lsq.m_over_k_s2[v],
                e(r_lsq.m_over_k_s2[v]));
  }
  const auto a_ce = accuracy(s, r_ce), a_lsq = accuracy(s, r_lsq);
  std::printf("paper CE: J %.3e, %d generations, %lld evaluations, %.2f s, band error %.4f\n", r_ce.objective,
              r_ce.generations, r_ce.evaluations, t_ce, a_ce.band_error);
  std::printf("LSQ:      J %.3e, rank %d, %.4f s, band error %.4f\n", r_lsq.objective, r_lsq.design_rank, t_lsq,
              a_lsq.band_error);
  std::ofstream(c.out / "table3_summary.csv") << "method,objective,generations,evaluations,seconds,band_error\n"
                                              << "paper_ce," << r_ce.objective << "," << r_ce.generations << ","
                                              << r_ce.evaluations << "," << t_ce << "," << a_ce.band_error << "\n"
                                              << "lsq," << r_lsq.objective << ",0,0," << t_lsq << ","
                                              << a_lsq.band_error << "\n";
  write_profiles(c.out / "table3_profiles.csv", s, {{"ce", &r_ce}, {"lsq", &r_lsq}});
  f.close();
  plot(c.out, "table3",
       "set xlabel 'vehicle'; set ylabel 'm/k (s^2)'; set style data histograms; set style fill solid 0.8\n"
       "plot '" + (c.out / "table3.csv").string() + "' using 4:xtic(1) title 'true', '' using 5 title 'paper Table 3', "
       "'' using 7 title 'CE (this)', '' using 9 title 'LSQ (this)'\n");
  return 0;
}

// ---------------------------------------------------------------------------- figure7
int figure7(const Common& c) {
  const auto& y = c.paper.figure7;
  const double mt = y.truth.m_kg, kt = y.truth.k_N_per_m;
  const double dm = y.delta.m_kg, dk = y.delta.k_N_per_m;
  auto local_fleet = [&](double m0, double k0) {
    return std::vector<SprungMassParameters>{{m0 - dm, k0 - dk}, {m0 + dm, k0 - dk}, {m0 - dm, k0 + dk}, {m0 + dm, k0 + dk}};
  };
  const auto truth = local_fleet(mt, kt);
  const Sim s = simulate(c.paper, c.seed, nullptr, &truth, INFINITY, 1);
  const FleetObjective obj(s.data);
  const auto &mr = y.m0_kg, &kr = y.k0_N_per_m;
  std::ofstream f(c.out / "figure7.csv");
  f << "m0_kg,k0_N_per_m,m0_over_k0,objective\n";
  for (double m0 = mr.first; m0 <= mr.last + 1e-6; m0 += mr.step) {
    for (double k0 = kr.first; k0 <= kr.last + 1e-6; k0 += kr.step) {
      std::vector<double> mk;
      for (const auto& p : local_fleet(m0, k0)) mk.push_back(p.m_over_k_s2());
      f << m0 << "," << k0 << "," << m0 / k0 << "," << obj(mk) << "\n";
    }
    f << "\n";  // gnuplot grid block
  }
  f.close();
  std::printf("Figure 7: objective on the (m0, k0) grid written; truth (%.0f, %.3g), m/k %.4f\n", mt, kt, mt / kt);
  std::vector<double> mk_true;
  for (const auto& p : truth) mk_true.push_back(p.m_over_k_s2());
  std::printf("  at the truth: J %.3e\n", obj(mk_true));
  for (const auto& [point, at] : {std::pair{"point_A", y.point_a}, std::pair{"point_B", y.point_b}}) {
    const double m0 = at.m_kg, k0 = at.k_N_per_m;
    std::vector<double> mk;
    for (const auto& p : local_fleet(m0, k0)) mk.push_back(p.m_over_k_s2());
    const auto r = evaluate_consensus(obj, mk);
    std::printf("  %s (%.0f, %.3g), m/k %.5f: J %.3e, band error of its consensus %.4f, mean spread %.2e m\n", point,
                m0, k0, m0 / k0, r.objective, accuracy(s, r).band_error,
                Eigen::Map<const Eigen::VectorXd>(r.spread_m.data(), static_cast<Eigen::Index>(r.spread_m.size())).mean());
    std::ofstream pf(c.out / (std::string("figure7_") + point + "_profiles.csv"));
    pf << "chainage_m";
    for (int p = 0; p < r.profiles.cols(); ++p) pf << ",vehicle_" << p + 1 << "_m";
    pf << "\n";
    for (Eigen::Index j = 0; j < r.profiles.rows(); ++j) {
      pf << r.grid_m[static_cast<std::size_t>(j)];
      for (int p = 0; p < r.profiles.cols(); ++p) pf << "," << r.profiles(j, p);
      pf << "\n";
    }
    pf.close();
    plot(c.out, std::string("figure7_") + point,
         "set xlabel 'chainage (m)'; set ylabel 'profile (m)'; set title '" + std::string(point) +
             ": profiles of the 4 vehicles'\nplot for [i=2:5] '" +
             (c.out / (std::string("figure7_") + point + "_profiles.csv")).string() + "' using 1:i with lines\n");
  }
  plot(c.out, "figure7",
       "set xlabel 'm0 (kg)'; set ylabel 'k0 (N/m)'; set title 'log10 objective, local fleets of 4 (Figure 7)'\n"
       "set view map; set pm3d at b interpolate 4,4; unset surface\n"
       "set label 1 'A' at " + std::to_string(y.point_a.m_kg) + "," + std::to_string(y.point_a.k_N_per_m) +
           " front tc rgb 'white'\n"
       "set label 2 'B' at " + std::to_string(y.point_b.m_kg) + "," + std::to_string(y.point_b.k_N_per_m) +
           " front tc rgb 'white'\n"
       // the line of the truth's m/k across the k0 range: equal m/k, equal profiles
       "set arrow from " + std::to_string(mt / kt * kr.first) + "," + std::to_string(kr.first) + " to " +
           std::to_string(mt / kt * kr.last) + "," + std::to_string(kr.last) + " nohead front lc rgb 'white' dt 2\n"
       "splot '" + (c.out / "figure7.csv").string() + "' using 1:2:(log10($4)) notitle\n");
  return 0;
}

// ---------------------------------------------------------------------------- table5
// Singular values of the spread-residual Jacobian at the truth, in log parameters
// (12 per vehicle: the paper's search space) or the 10 improved groups per vehicle.
Eigen::VectorXd jacobian_singular_values(const FleetObjective& obj, const std::vector<HalfCarParameters>& truth,
                                         bool groups) {
  const std::size_t V = truth.size();
  const int per = groups ? kHalfCarGroupCount : static_cast<int>(kHalfCarParameterCount);
  auto residual = [&](const std::vector<HalfCarParameters>& p) {
    Eigen::MatrixXd R = obj.profiles(p);
    obj.detrend_columns(R);
    const Eigen::VectorXd mean = R.rowwise().mean();
    R.colwise() -= mean;
    return Eigen::VectorXd(Eigen::Map<Eigen::VectorXd>(R.data(), R.size()));
  };
  const double h = 1e-5;
  Eigen::MatrixXd J(residual(truth).size(), static_cast<Eigen::Index>(V) * per);
  for (std::size_t v = 0; v < V; ++v)
    for (int i = 0; i < per; ++i) {
      std::vector<HalfCarParameters> a = truth, b = truth;
      if (groups) {
        Eigen::VectorXd g = half_car_groups(truth[v]);
        const double L = truth[v].wheelbase_m();
        Eigen::VectorXd ga = g, gb = g;
        ga(i) += h, gb(i) -= h;
        a[v] = half_car_from_groups(ga, L, truth[v].ms_kg);
        b[v] = half_car_from_groups(gb, L, truth[v].ms_kg);
      } else {
        auto x = to_array(truth[v]), xa = x, xb = x;
        xa[static_cast<std::size_t>(i)] *= std::exp(h), xb[static_cast<std::size_t>(i)] *= std::exp(-h);
        a[v] = half_car_from_array(xa), b[v] = half_car_from_array(xb);
      }
      J.col(static_cast<Eigen::Index>(v) * per + i) = (residual(a) - residual(b)) / (2 * h);
    }
  // scale each column to unit norm so units do not matter, then SVD
  return Eigen::JacobiSVD<Eigen::MatrixXd>(J.colwise().normalized()).singularValues();
}

int table5(const Common& c, bool run_paper) {
  const auto& truth = c.paper.table4.vehicles;  // D1 = D2 = Table 1's
  const HalfCarParameters initial = c.paper.table4.initial_values;
  const Sim s = simulate(c.paper, c.seed, &truth, nullptr, INFINITY, 1);
  const FleetObjective obj(s.data);
  std::printf("Table 5 fleet: %zu half-cars, %zu samples per pass, grid %zu points (%.1f m)\n", truth.size(),
              s.data.passes[0].body.x_m.size(), s.data.grid_size, s.data.spacing_m * (s.data.grid_size - 1));
  std::printf("  J at the truth %.3e, at the Table 4 initial values %.3e\n", obj(truth),
              obj(std::vector<HalfCarParameters>(truth.size(), initial)));
  ConsensusOptions imp;
  imp.half_car_initial = initial;
  imp.objective.threads = c.threads;
  auto t0 = std::chrono::steady_clock::now();
  const auto r_imp = solve_consensus(s.data, imp);
  const double t_imp = seconds_since(t0);
  ConsensusResult r_ce;
  double t_ce = 0;
  if (run_paper) {
    ConsensusOptions ce = paper_ce(c);
    ce.half_car_initial = initial;
    t0 = std::chrono::steady_clock::now();
    r_ce = solve_consensus(s.data, ce);
    t_ce = seconds_since(t0);
    std::fprintf(stderr, "\n");
  }
  const auto a_imp = accuracy(s, r_imp);
  std::printf("improved: J %.3e, band error %.4f, %.3f s, %d LM iterations, %lld evaluations (%s)\n", r_imp.objective,
              a_imp.band_error, t_imp, r_imp.refine_iterations, r_imp.evaluations, r_imp.stop_reason.c_str());
  Accuracy a_ce{NAN, NAN, NAN};
  if (run_paper) {
    a_ce = accuracy(s, r_ce);
    std::printf("paper CE: J %.3e, band error %.4f, %.1f s, %d generations, %lld evaluations (%s)\n", r_ce.objective,
                a_ce.band_error, t_ce, r_ce.generations, r_ce.evaluations, r_ce.stop_reason.c_str());
  }
  std::ofstream f(c.out / "table5.csv");
  f << "vehicle,parameter,true,improved,improved_error_pct,improved_ratio_error_pct,paper_ce,paper_ce_error_pct,"
       "paper_ce_ratio_error_pct\n";
  // ratio error: X/ms compared with the truth's X/ms (scale-free); D1, D2 compared directly
  std::printf("parameter errors %% (improved, scale-free ratio to ms | paper CE raw, ratio):\n");
  for (std::size_t v = 0; v < truth.size(); ++v) {
    const auto t = to_array(truth[v]), im = to_array(r_imp.half_car[v]);
    const auto pc = run_paper ? to_array(r_ce.half_car[v]) : t;
    std::printf("  vehicle %zu:", v + 1);
    for (std::size_t i = 0; i < kHalfCarParameterCount; ++i) {
      const bool lever = i >= 10;
      auto raw = [&](const std::array<double, kHalfCarParameterCount>& x) { return 100 * (x[i] / t[i] - 1); };
      auto ratio = [&](const std::array<double, kHalfCarParameterCount>& x) {
        return lever ? raw(x) : 100 * ((x[i] / x[0]) / (t[i] / t[0]) - 1);
      };
      f << v + 1 << "," << kHalfCarParameterNames[i] << "," << t[i] << "," << im[i] << "," << raw(im) << ","
        << ratio(im) << "," << (run_paper ? pc[i] : NAN) << "," << (run_paper ? raw(pc) : NAN) << ","
        << (run_paper ? ratio(pc) : NAN) << "\n";
      if (i > 0) std::printf(" %s %+.1f", std::string(kHalfCarParameterNames[i]).substr(0, 3).c_str(), ratio(im));
    }
    if (run_paper) {
      std::printf("\n      paper CE raw:");
      for (std::size_t i = 0; i < kHalfCarParameterCount; ++i) std::printf(" %+.0f", 100 * (pc[i] / t[i] - 1));
    }
    std::printf("\n");
  }
  std::ofstream(c.out / "table5_summary.csv")
      << "method,objective,band_error,seconds,generations,evaluations\n"
      << "improved," << r_imp.objective << "," << a_imp.band_error << "," << t_imp << "," << r_imp.generations << ","
      << r_imp.evaluations << "\n"
      << "paper_ce," << (run_paper ? r_ce.objective : NAN) << "," << a_ce.band_error << "," << t_ce << ","
      << r_ce.generations << "," << r_ce.evaluations << "\n";
  f.close();
  if (run_paper)
    write_profiles(c.out / "table5_profiles.csv", s, {{"improved", &r_imp}, {"paper_ce", &r_ce}});
  else
    write_profiles(c.out / "table5_profiles.csv", s, {{"improved", &r_imp}});
  plot(c.out, "table5_profiles",
       "set xlabel 'chainage (m)'; set ylabel 'elevation (m)'; set title 'Table 4 fleet consensus vs truth'\n"
       "plot '" + (c.out / "table5_profiles.csv").string() + "' using 1:2 with lines lw 2, '' using 1:3 with lines" +
           (run_paper ? ", '' using 1:5 with lines" : "") + "\n");
  // Invariances: singular values of the residual Jacobian at the truth
  const auto sv12 = jacobian_singular_values(obj, truth, false);
  const auto sv10 = jacobian_singular_values(obj, truth, true);
  std::ofstream sf(c.out / "table5_jacobian_singular_values.csv");
  sf << "index,paper_12_per_vehicle,groups_10_per_vehicle\n";
  for (Eigen::Index i = 0; i < sv12.size(); ++i)
    sf << i << "," << sv12(i) / sv12(0) << "," << (i < sv10.size() ? sv10(i) / sv10(0) : NAN) << "\n";
  std::printf("Jacobian at the truth (unit columns), singular values / largest:\n  12 per vehicle, smallest 8:");
  for (Eigen::Index i = sv12.size() - 8; i < sv12.size(); ++i) std::printf(" %.1e", sv12(i) / sv12(0));
  std::printf("\n  10 groups per vehicle, smallest 4:");
  for (Eigen::Index i = sv10.size() - 4; i < sv10.size(); ++i) std::printf(" %.1e", sv10(i) / sv10(0));
  std::printf("\n");
  sf.close();
  plot(c.out, "table5_singular_values",
       "set logscale y; set xlabel 'index'; set ylabel 'singular value / largest'\n"
       "plot '" + (c.out / "table5_jacobian_singular_values.csv").string() +
           "' using 1:2 with linespoints, '' using 1:3 with linespoints\n");
  return 0;
}

// ---------------------------------------------------------------------------- noise
std::vector<HalfCarParameters> half_car_fleet(const std::vector<HalfCarParameters>& base, std::size_t n,
                                              std::mt19937_64& rng) {
  std::vector<HalfCarParameters> out;
  std::uniform_real_distribution<double> u(0.85, 1.15);
  for (std::size_t v = 0; v < n; ++v) {
    HalfCarParameters p = base[v % base.size()];
    if (v >= base.size())
      for (double* x : {&p.ms_kg, &p.Is_kgm2, &p.mu1_kg, &p.mu2_kg, &p.Ks1_N_per_m, &p.Ks2_N_per_m, &p.Cs1_Ns_per_m,
                        &p.Cs2_Ns_per_m, &p.Kt1_N_per_m, &p.Kt2_N_per_m})
        *x *= u(rng);
    out.push_back(p);
  }
  return out;
}

std::vector<SprungMassParameters> sprung_fleet(const std::vector<SprungMassParameters>& base, std::size_t n,
                                               std::mt19937_64& rng) {
  std::vector<SprungMassParameters> out;
  std::uniform_real_distribution<double> m(12000, 19000), k(1.1e6, 4.5e6);
  for (std::size_t v = 0; v < n; ++v) out.push_back(v < base.size() ? base[v] : SprungMassParameters{m(rng), k(rng)});
  return out;
}

int noise(const Common& c, int repeats) {
  const auto& sm = c.paper.table2.vehicles;
  const auto& hc = c.paper.table4.vehicles;
  const HalfCarParameters initial = c.paper.table4.initial_values;
  const std::size_t paper_fleet = hc.size();            // the paper's fleet size (6)
  const double paper_snr = c.paper.noise_snr_power_ratio;  // the paper's "1 % noise" (SNR 100)
  std::ofstream f(c.out / "noise.csv");
  f << "study,model,snr,fleet_size,repeat,band_error,band_error_true_parameters,iri_true_m_per_km,iri_est_m_per_km,iri_error,objective\n";
  auto run = [&](const std::string& study, bool half, double snr, std::size_t n, int rep) {
    std::mt19937_64 rng(c.seed * 7919 + n * 31 + static_cast<std::uint64_t>(rep));
    std::mt19937_64 rng_copy = rng;
    Sim s;
    ConsensusResult r;
    ConsensusOptions o;
    o.objective.threads = c.threads;
    o.half_car_initial = initial;
    if (half) {
      const auto fleet = half_car_fleet(hc, n, rng);
      s = simulate(c.paper, c.seed + static_cast<std::uint64_t>(rep), &fleet, nullptr, snr,
                   17 + static_cast<std::uint64_t>(rep));
    } else {
      const auto fleet = sprung_fleet(sm, n, rng);
      s = simulate(c.paper, c.seed + static_cast<std::uint64_t>(rep), nullptr, &fleet, snr,
                   17 + static_cast<std::uint64_t>(rep));
    }
    r = std::isfinite(snr) ? solve_consensus_two_band(s.data, s.calibration_data, o) : solve_consensus(s.data, o);
    const auto a = accuracy(s, r);
    // the same data inverted with the true parameters (what calibration could at best give)
    const FleetObjective obj(s.data);
    double oracle = NAN;
    if (half) {
      const auto fleet = half_car_fleet(hc, n, rng_copy);
      oracle = accuracy(s, evaluate_consensus(obj, fleet)).band_error;
    } else {
      std::vector<double> mk;
      for (const auto& p : sprung_fleet(sm, n, rng_copy)) mk.push_back(p.m_over_k_s2());
      oracle = accuracy(s, evaluate_consensus(obj, mk)).band_error;
    }
    const double iri_err = std::abs(a.iri_est - a.iri_true) / a.iri_true;
    f << study << "," << (half ? "half_car" : "sprung_mass") << "," << snr << "," << n << "," << rep << ","
      << a.band_error << "," << oracle << "," << a.iri_true << "," << a.iri_est << "," << iri_err << "," << r.objective << "\n";
    std::printf("    %s %s SNR %g n %zu rep %d: band error %.4f (true parameters %.4f), IRI error %.4f\n",
                study.c_str(), half ? "half_car" : "sprung_mass", snr, n, rep, a.band_error, oracle, iri_err);
    return std::pair{a.band_error, iri_err};
  };
  // One point of a study: the mean over the seeded repetitions, printed.
  auto point = [&](const std::string& study, bool half, double snr, std::size_t n) {
    double be = 0, ie = 0;
    for (int rep = 0; rep < repeats; ++rep) {
      const auto [b, i] = run(study, half, snr, n, rep);
      be += b / repeats, ie += i / repeats;
    }
    std::printf("%-12s %-11s %5.0f  %5zu  %.4f                   %.4f\n", study.c_str(),
                half ? "half_car" : "sprung_mass", snr, n, be, ie);
  };
  std::printf("study        model        SNR   fleet  band error (mean of %d)  IRI error\n", repeats);
  for (bool half : {false, true}) {
    for (double snr : {double(INFINITY), 1000.0, 100.0, 30.0, 10.0}) point("snr", half, snr, paper_fleet);
    for (std::size_t n : {std::size_t{2}, std::size_t{4}, std::size_t{6}, std::size_t{12}, std::size_t{24}})
      point("fleet_size", half, paper_snr, n);
  }
  f.close();
  const std::string csv = (c.out / "noise.csv").string();
  plot(c.out, "noise_snr",
       "set logscale x; set logscale y; set xlabel 'SNR (power ratio; inf plotted at 1e5)'; set ylabel 'error'\n"
       "set title 'Consensus error vs SNR, " + std::to_string(paper_fleet) + " vehicles'\n"
       "plot '" + csv + "' using ($4==" + std::to_string(paper_fleet) +
           " && strcol(1) eq 'snr' && strcol(2) eq 'sprung_mass' ? ($3>1e30?1e5:$3) : 1/0):6 "
       "with points title 'sprung band', '' using ($4==" + std::to_string(paper_fleet) +
           " && strcol(1) eq 'snr' && strcol(2) eq 'half_car' ? ($3>1e30?1e5:$3) : 1/0):6 "
       "with points title 'half-car band', '' using (strcol(1) eq 'snr' && strcol(2) eq 'half_car' ? ($3>1e30?1e5:$3) : 1/0):10 "
       "with points title 'half-car IRI'\n");
  plot(c.out, "noise_fleet_size",
       "set logscale x; set logscale y; set xlabel 'fleet size'; set ylabel 'error'; set title 'SNR " +
           std::to_string(static_cast<int>(paper_snr)) + "'\n"
       "plot '" + csv + "' using (strcol(1) eq 'fleet_size' && strcol(2) eq 'sprung_mass' ? $4 : 1/0):6 with points "
       "title 'sprung band', '' using (strcol(1) eq 'fleet_size' && strcol(2) eq 'half_car' ? $4 : 1/0):6 with points "
       "title 'half-car band', '' using (strcol(1) eq 'fleet_size' && strcol(2) eq 'half_car' ? $4 : 1/0):10 with points "
       "title 'half-car IRI'\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Keenahan, Ren & O'Brien (2019) studies: Table 3, Figure 7, Table 5, noise"};
  Common c;
  app.add_option("--paper-yaml", c.yaml, "paper figures")->check(CLI::ExistingFile);
  app.add_option("--out", c.out, "output directory")->required();
  app.add_option("--threads", c.threads, "threads of the objective");
  app.add_option("--seed", c.seed, "road / CE seed");
  app.add_option("--population", c.population, "CE population (paper-faithful)");
  app.add_option("--generations", c.generations, "CE generation limit (paper-faithful)");
  app.require_subcommand(1);
  auto* t3 = app.add_subcommand("table3", "Table 2 fleet: m/k by paper CE and least squares vs Table 3");
  auto* f7 = app.add_subcommand("figure7", "objective contours over (m0, k0), points A and B");
  auto* t5 = app.add_subcommand("table5", "Table 4 half-car fleet: parameter errors, band error, invariances");
  bool skip_paper = false;
  t5->add_flag("--skip-paper", skip_paper, "improved mode only");
  auto* nz = app.add_subcommand("noise", "band and IRI error vs SNR and fleet size");
  int repeats = 3;
  nz->add_option("--repeats", repeats, "seeded repetitions per point");
  CLI11_PARSE(app, argc, argv);
  fs::create_directories(c.out);
  try {
    c.paper = load_keenahan2019(c.yaml);
    if (*t3) return table3(c);
    if (*f7) return figure7(c);
    if (*t5) return table5(c, !skip_paper);
    if (*nz) return noise(c, repeats);
  } catch (const std::exception& e) {
    std::cerr << "paper_studies: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
