#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <unistd.h>

#include "roadfleet/pipeline/alignment.h"
#include "roadfleet/pipeline/evaluation.h"
#include "roadfleet/pipeline/pipeline_config.h"
#include "roadfleet/pipeline/section_solver.h"
#include "roadfleet/pipeline/solve_outputs.h"
#include "roadfleet/road/iso8608.h"
#include "roadfleet/scenario/scenario.h"

namespace roadfleet {
namespace {

namespace fs = std::filesystem;

TEST(PipelineConfig, DefaultFileMatchesDefaults) {
  const PipelineConfig c = load_pipeline_config(fs::path(ROADFLEET_SOURCE_DIR) / "config/pipeline.yaml");
  const PipelineConfig d;
  EXPECT_EQ(c.grid_spacing_m, d.grid_spacing_m);
  EXPECT_EQ(c.section_margin_m, d.section_margin_m);
  EXPECT_EQ(c.min_coverage_margin_m, d.min_coverage_margin_m);
  EXPECT_EQ(c.road_end_allowance_m, d.road_end_allowance_m);
  EXPECT_EQ(c.min_fast_path_passes, d.min_fast_path_passes);
  EXPECT_EQ(c.max_disagreement, d.max_disagreement);
  EXPECT_EQ(c.map_matching.speed_error_mps, d.map_matching.speed_error_mps);
  EXPECT_EQ(c.min_distinct_vehicles, d.min_distinct_vehicles);
  EXPECT_EQ(c.shortest_wavelength_m, d.shortest_wavelength_m);
  EXPECT_EQ(c.drift_cutoff_wavelength_m, d.drift_cutoff_wavelength_m);
  EXPECT_EQ(c.newmark_gamma, d.newmark_gamma);
  EXPECT_EQ(c.alignment.max_lag_m, d.alignment.max_lag_m);
  EXPECT_EQ(c.calibrate_sections, d.calibrate_sections);
  EXPECT_NEAR(c.iri.speed_mps, d.iri.speed_mps, 1e-9);
  EXPECT_EQ(c.consensus.refine, d.consensus.refine);
  EXPECT_EQ(c.calibration_shortest_wavelength_m, d.calibration_shortest_wavelength_m);
  EXPECT_EQ(c.consensus.half_car_initial, d.consensus.half_car_initial);
  EXPECT_EQ(c.consensus.sprung_initial, d.consensus.sprung_initial);
  EXPECT_EQ(c.consensus.half_car_start_templates, d.consensus.half_car_start_templates);
  EXPECT_EQ(c.consensus.plausibility_weight, d.consensus.plausibility_weight);
  EXPECT_EQ(c.calibration_band_edges_m, d.calibration_band_edges_m);
  EXPECT_EQ(c.half_car_pass_power.noise_share_from, d.half_car_pass_power.noise_share_from);
  EXPECT_EQ(c.half_car_pass_power.noise_share_to, d.half_car_pass_power.noise_share_to);
  EXPECT_EQ(c.alignment.coarse_min_wavelength_m, d.alignment.coarse_min_wavelength_m);
  EXPECT_EQ(c.alignment.far_max_lag_m, d.alignment.far_max_lag_m);
  const auto& cr = c.consensus.plausible_ranges;
  const auto& dr = d.consensus.plausible_ranges;
  for (const auto& [a, b] : {std::pair{cr.suspension_frequency_hz, dr.suspension_frequency_hz},
                             {cr.wheel_hop_frequency_hz, dr.wheel_hop_frequency_hz},
                             {cr.damping_ratio, dr.damping_ratio},
                             {cr.static_tyre_deflection_m, dr.static_tyre_deflection_m},
                             {cr.unsprung_mass_ratio, dr.unsprung_mass_ratio},
                             {cr.pitch_dynamic_index, dr.pitch_dynamic_index}}) {
    EXPECT_EQ(a.min, b.min);
    EXPECT_EQ(a.max, b.max);
  }
}

TEST(PipelineConfig, ErrorsNameFileAndKey) {
  try {
    parse_pipeline_config(YAML::Load("alignment: {max_lagg_m: 3}"), "cfg.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cfg.yaml: alignment.max_lagg_m: unknown key"), std::string::npos) << e.what();
  }
  try {
    parse_pipeline_config(YAML::Load("grid_spacing_m: abc"), "cfg.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cfg.yaml: grid_spacing_m"), std::string::npos) << e.what();
  }
  try {
    parse_pipeline_config(YAML::Load("alignment: {reference_candidates: 0}"), "cfg.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cfg.yaml: alignment.reference_candidates: must be >= 1"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(parse_pipeline_config(YAML::Load("alignment: {reference_candidates: 1}"), "x").alignment.reference_candidates, 1u);
  try {
    parse_pipeline_config(YAML::Load("newmark_gamma: 0.5"), "cfg.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cfg.yaml: newmark_gamma: expected 0.5 < gamma <= 1"), std::string::npos) << e.what();
  }
  EXPECT_EQ(parse_pipeline_config(YAML::Load("newmark_gamma: 0.55"), "x").newmark_gamma, 0.55);
  try {
    parse_pipeline_config(YAML::Load("half_car_pass_power: {noise_share_from: 0.3, noise_share_to: 0.2}"), "cfg.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cfg.yaml: half_car_pass_power.noise_share_to: must be > noise_share_from"),
              std::string::npos)
        << e.what();
  }
  // Off: the ramp never reaches a noise share (at most 1).
  const PassPowerRamp off = parse_pipeline_config(YAML::Load("half_car_pass_power: {noise_share_from: 1}"), "x").half_car_pass_power;
  EXPECT_EQ(off.weight(0.99), 0.0);
  const PassPowerRamp ramp;
  EXPECT_EQ(ramp.weight(0.1), 0.0);
  EXPECT_NEAR(ramp.weight(0.3), 0.5, 1e-12);
  EXPECT_EQ(ramp.weight(0.5), 1.0);
  EXPECT_EQ(ramp.weight(std::numeric_limits<double>::quiet_NaN()), 0.0);  // no noise twins
  for (const char* bad : {"consensus: {plausible_ranges: {damping_ratio: [0.5, 0.1]}}",
                          "consensus: {plausible_ranges: {damping_ratio: 0.1}}",
                          "consensus: {plausible_ranges: {damping: [0.1, 0.5]}}"}) {
    try {
      parse_pipeline_config(YAML::Load(bad), "cfg.yaml");
      FAIL() << bad;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("cfg.yaml: consensus.plausible_ranges.damping"), std::string::npos)
          << e.what();
    }
  }
  const auto ranges = parse_pipeline_config(
      YAML::Load("consensus: {plausibility_weight: 0, plausible_ranges: {damping_ratio: [0.1, 0.5]}}"), "x");
  EXPECT_EQ(ranges.consensus.plausibility_weight, 0.0);
  EXPECT_EQ(ranges.consensus.plausible_ranges.damping_ratio.min, 0.1);
  EXPECT_EQ(ranges.consensus.plausible_ranges.damping_ratio.max, 0.5);
  for (const char* bad : {"calibration_band_edges_m: [3]", "calibration_band_edges_m: [3, 1.5]",
                          "calibration_band_edges_m: [0, 3]", "calibration_band_edges_m: abc"}) {
    try {
      parse_pipeline_config(YAML::Load(bad), "cfg.yaml");
      FAIL() << bad;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("cfg.yaml: calibration_band_edges_m"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(parse_pipeline_config(YAML::Load("calibration_band_edges_m: [1.5, 3, 50]"), "x").calibration_band_edges_m,
            (std::vector<double>{1.5, 3, 50}));
  const auto c = parse_pipeline_config(YAML::Load("wheelbase_m: {veh-01: 4.1}\nmin_distinct_vehicles: 2"), "x");
  EXPECT_EQ(wheelbase_for(c, "veh-01"), 4.1);
  EXPECT_EQ(wheelbase_for(c, "veh-02"), 4.75);
  EXPECT_EQ(c.min_distinct_vehicles, 2u);
}

TEST(Alignment, ProfileShiftedBy8mIsFound) {
  const double h = 0.05;
  Iso8608Options o;
  o.start_m = -20;
  const RoadProfile road = generate_iso8608_profile(Iso8608Class::B, 180.0, h, 7, o);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0, 1e-4);
  const std::size_t n = 2000;  // 100 m from chainage 0
  std::vector<double> ref(n), mov(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double x = static_cast<double>(j) * h;
    ref[j] = road.at(x) + noise(rng);
    mov[j] = road.at(x - 8.0 + 0.013) + noise(rng);  // moving's chainage too large by 7.987 m
  }
  const AlignmentResult r = align_profiles(ref, mov, h, 10.0);
  EXPECT_TRUE(r.valid);
  EXPECT_NEAR(r.offset_m, 7.987, 0.02);
  EXPECT_GT(r.correlation, 0.9);
  const AlignmentResult none = align_profiles(ref, mov, h, 5.0);  // outside the window
  EXPECT_FALSE(none.valid);
}

// align_profiles by the definition: each lag's sums over its overlap, one lag at a time.
AlignmentResult align_profiles_one_lag_at_a_time(std::span<const double> ra, std::span<const double> rb, double h,
                                                 double max_lag_m, double min_wl, double max_wl) {
  const BandPassedProfile pa = band_passed_profile(ra, h, min_wl, max_wl), pb = band_passed_profile(rb, h, min_wl, max_wl);
  const long K = static_cast<long>(std::floor(max_lag_m / h)), n = static_cast<long>(ra.size());
  std::vector<double> c(2 * K + 1, NAN);
  const double min_overlap = std::max(8.0, 2.0 * max_wl / h);
  for (long k = -K; k <= K; ++k) {
    const long j0 = std::max<long>(static_cast<long>(pa.first), static_cast<long>(pb.first) - k);
    const long j1 = std::min<long>(static_cast<long>(pa.last), static_cast<long>(pb.last) - k);
    if (j1 - j0 < min_overlap || j1 > n) continue;
    double sab = 0, saa = 0, sbb = 0;
    for (long j = j0; j < j1; ++j) {
      const double x = pa.values[j], y = pb.values[j + k];
      sab += x * y;
      saa += x * x;
      sbb += y * y;
    }
    if (saa > 0 && sbb > 0) c[k + K] = sab / std::sqrt(saa * sbb);
  }
  long best = -1;
  for (long i = 0; i < static_cast<long>(c.size()); ++i)
    if (std::isfinite(c[i]) && (best < 0 || c[i] > c[best])) best = i;
  AlignmentResult r;
  if (best < 0) return r;
  double frac = 0.0;
  const bool interior = best > 0 && best + 1 < static_cast<long>(c.size()) && std::isfinite(c[best - 1]) &&
                        std::isfinite(c[best + 1]);
  if (interior) {
    const double den = c[best - 1] - 2 * c[best] + c[best + 1];
    if (den < 0) frac = 0.5 * (c[best - 1] - c[best + 1]) / den;
  }
  r.offset_m = (static_cast<double>(best - K) + frac) * h;
  r.correlation = c[best];
  r.valid = interior;
  return r;
}

TEST(Alignment, LagSumsByFftGiveTheOneLagAtATimeResult) {
  const double h = 0.05;
  std::mt19937_64 rng(9);
  std::normal_distribution<double> noise(0, 1e-3);
  for (int trial = 0; trial < 6; ++trial) {
    const std::size_t n = 1500 + 97 * trial;
    std::vector<double> a(n), b(n);
    for (std::size_t j = 0; j < n; ++j) a[j] = noise(rng);
    for (std::size_t j = 0; j < n; ++j) b[j] = 0.7 * a[(j + 31 * trial) % n] + 0.3 * noise(rng);
    // NaN ends of different lengths, so the lags' overlaps end unevenly.
    std::fill(a.begin(), a.begin() + 13 * trial, NAN);
    std::fill(b.end() - 7 * trial, b.end(), NAN);
    for (double lag_m : {10.0, 1.5, 0.17}) {
      const AlignmentResult fast = align_profiles(a, b, h, lag_m, 1.0, 30.0);
      const AlignmentResult slow = align_profiles_one_lag_at_a_time(a, b, h, lag_m, 1.0, 30.0);
      // Round-off only: the same peak lag, its parabola to 1e-9 of a sample.
      EXPECT_NEAR(fast.offset_m, slow.offset_m, 1e-9 * h) << trial << " " << lag_m;
      EXPECT_NEAR(fast.correlation, slow.correlation, 1e-12) << trial << " " << lag_m;
      EXPECT_EQ(fast.valid, slow.valid) << trial << " " << lag_m;
    }
  }
}

TEST(Alignment, WindowedFollowsAChainageStretch) {
  // A pass whose chainage runs 0.5 % long (speed read high): offset grows along it.
  const double h = 0.05;
  Iso8608Options o;
  o.start_m = -20;
  const RoadProfile road = generate_iso8608_profile(Iso8608Class::B, 200.0, h, 9, o);
  const std::size_t n = 2800;  // 140 m
  std::vector<double> ref(n), mov(n), truth(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double x = static_cast<double>(j) * h;
    truth[j] = 0.005 * (x - 70.0);  // moving reads x + truth at road point x
    ref[j] = road.at(x);
    mov[j] = road.at(x - truth[j]);
  }
  const std::vector<double> off = align_profiles_windowed(ref, mov, h, {});
  double worst = 0;
  for (std::size_t j = 400; j + 400 < n; ++j) worst = std::max(worst, std::abs(off[j] - truth[j]));
  std::printf("windowed alignment of a 0.5 %% stretch (+-0.35 m): worst error %.3f m\n", worst);
  EXPECT_LT(worst, 0.05);
}

// A small campaign: 400 m road, sprung-mass vehicles (fast consensus).
ScenarioConfig small_scenario(VehicleModel model, std::size_t vehicles) {
  ScenarioConfig sc;
  sc.road_length_m = 400;
  sc.turn_deg = 30;
  sc.max_start_offset_m = 10;
  sc.model = model;
  sc.vehicles = vehicles;
  sc.passes_per_vehicle = 1;
  sc.seed = 11;
  return sc;
}

TEST(SectionSolver, SegmentsCoverSectionsWithMargins) {
  const Scenario s = simulate_scenario(small_scenario(VehicleModel::sprung_mass, 1));
  PipelineConfig pc;
  std::vector<std::string> warnings;
  const auto segs = segment_pass(s.network.network, s.passes[0], pc, &warnings);
  ASSERT_GE(segs.size(), 2u);
  bool road_end_section = false;
  for (const auto& g : segs) {
    const Section sec = *s.network.network.find_section(g.section_id);
    EXPECT_LE(g.front_chainage_m.front(), sec.start_m - pc.min_coverage_margin_m);
    // At the road's end: to within road_end_allowance_m of it (both axles).
    road_end_section |= sec.at_road_end();
    EXPECT_GE(g.front_chainage_m.back(), sec.at_road_end() ? sec.end_m - pc.road_end_allowance_m
                                                           : sec.end_m + pc.min_coverage_margin_m);
    EXPECT_GE(g.front_chainage_m.front(), sec.start_m - pc.section_margin_m - 0.1);
    EXPECT_EQ(g.accel_mps2.size(), g.front_chainage_m.size());
    EXPECT_TRUE(g.pitch_rate_radps.empty());
  }
  EXPECT_TRUE(road_end_section);
}

TEST(SectionSolver, PassShifted8mIsRealigned) {
  const Scenario s = simulate_scenario(small_scenario(VehicleModel::sprung_mass, 4));
  PipelineConfig pc;
  const auto& net = s.network.network;
  std::vector<PassSegment> segs;
  for (const auto& p : s.passes)
    for (auto& g : segment_pass(net, p, pc)) segs.push_back(std::move(g));
  const std::string id = "R1/fwd/2";
  std::vector<PassSegment> sec_segs;
  for (auto& g : segs)
    if (g.section_id == id) sec_segs.push_back(g);
  ASSERT_EQ(sec_segs.size(), 4u);
  const Section sec = *net.find_section(id);
  CalibrationBook book0 = make_calibration_book(pc);
  const SectionResult r0 = solve_section(sec, sec_segs, book0, pc);
  ASSERT_TRUE(r0.has_profile()) << r0.message;
  for (double& c : sec_segs[1].front_chainage_m) c += 8.0;  // GPS 8 m off
  CalibrationBook book = make_calibration_book(pc);
  const SectionResult r = solve_section(sec, sec_segs, book, pc);
  ASSERT_TRUE(r.has_profile()) << r.message;
  ASSERT_EQ(r.alignments.size(), 4u);
  for (const auto& a : r.alignments) EXPECT_TRUE(a.valid);
  // Relative to the unshifted solve: the shifted pass moves by 8 m, the others stay.
  const double d1 = r.alignments[1].offset_m - r0.alignments[1].offset_m;
  const double d0 = r.alignments[0].offset_m - r0.alignments[0].offset_m;
  EXPECT_NEAR(d1 - d0, 8.0, 0.2);
  std::printf("offsets unshifted/shifted:");
  for (std::size_t k = 0; k < 4; ++k) std::printf(" %.3f/%.3f", r0.alignments[k].offset_m, r.alignments[k].offset_m);
  std::printf("\n");
  const auto e0 = evaluate_profile(id, r0.chainage_m, r0.elevation_m, s.true_profile);
  const auto e = evaluate_profile(id, r.chainage_m, r.elevation_m, s.true_profile);
  EXPECT_NEAR(e.band_error, e0.band_error, 0.05);
}

TEST(SectionSolver, PassesThatDisagreeAreFlaggedNotAveraged) {
  const Scenario s = simulate_scenario(small_scenario(VehicleModel::half_car, 3));
  PipelineConfig pc;
  std::vector<PassSegment> segs;
  for (const auto& p : s.passes)
    for (auto& g : segment_pass(s.network.network, p, pc))
      if (g.section_id == "R1/fwd/2") segs.push_back(std::move(g));
  const Section sec = *s.network.network.find_section("R1/fwd/2");
  const CalibrationBook book = make_calibration_book(pc);
  const SectionResult r = solve_section(sec, segs, book, pc);
  ASSERT_TRUE(r.has_profile()) << r.message;
  std::printf("consistent half-car section: J = %.4f\n", r.objective);
  // Below max_disagreement (0.3): 0.147 since D32, whose search no longer damps the noise
  // (before < 0.1); the flag reads it net of the passes' noise.
  EXPECT_LT(r.objective, 0.2);
  // The same passes held to a disagreement they cannot meet: flagged, no profile, no calibration.
  PipelineConfig strict = pc;
  strict.max_disagreement = 1e-6;
  const SectionResult flagged = solve_section(sec, segs, book, strict);
  EXPECT_EQ(flagged.status, SectionStatus::inconsistent_passes);
  EXPECT_FALSE(flagged.has_profile());
  EXPECT_TRUE(flagged.calibrations.empty());
  EXPECT_NE(flagged.message.find("passes disagree"), std::string::npos) << flagged.message;
}

TEST(SectionSolver, InsufficientVehiclesAndFastPathCarry) {
  const Scenario s = simulate_scenario(small_scenario(VehicleModel::sprung_mass, 3));
  PipelineConfig pc;
  pc.calibrate_sections = 1;
  CalibrationBook book = make_calibration_book(pc);
  const SolveReport rep = solve_offline(s.network.network, s.passes, pc, book);
  std::size_t solved = 0, fast = 0;
  for (const auto& r : rep.sections) {
    solved += r.status == SectionStatus::solved;
    fast += r.status == SectionStatus::fast_path;
    ASSERT_TRUE(r.has_profile()) << r.section.section_id << ": " << r.message;
    const auto e = evaluate_profile(r.section.section_id, r.chainage_m, r.elevation_m, s.true_profile);
    std::printf("%s %s band err %.3f IRI err %.1f %%\n", r.section.section_id.c_str(), to_string(r.status), e.band_error,
                100 * e.iri_error);
    EXPECT_GT(e.band_correlation, 0.9);
  }
  EXPECT_EQ(solved, 1u);  // the first section calibrates everyone ...
  EXPECT_GE(fast, 1u);    // ... the others go the fast path
  EXPECT_EQ(book.size(), 3u);
  for (const auto& c : book.all()) EXPECT_TRUE(book.is_calibrated(c.vehicle_id));
  // Calibrated m/k close to the truth.
  for (const auto& v : s.vehicles) {
    const auto* c = book.find(v.vehicle_id);
    ASSERT_NE(c, nullptr);
    const auto& t = std::get<SprungMassParameters>(v.parameters);
    const auto& f = std::get<SprungMassParameters>(c->parameters.parameters);
    EXPECT_NEAR(f.m_kg / f.k_N_per_m, t.m_kg / t.k_N_per_m, 0.05 * t.m_kg / t.k_N_per_m);
  }

  // Two vehicles, none calibrated: insufficient.
  const Scenario s2 = simulate_scenario(small_scenario(VehicleModel::sprung_mass, 2));
  CalibrationBook empty = make_calibration_book(pc);
  const SolveReport rep2 = solve_offline(s2.network.network, s2.passes, pc, empty);
  ASSERT_FALSE(rep2.sections.empty());
  for (const auto& r : rep2.sections) EXPECT_EQ(r.status, SectionStatus::insufficient_vehicles);
  // Same two vehicles known: too few passes for the fast path (min_fast_path_passes 3) ...
  CalibrationBook known = make_calibration_book(pc);
  for (const auto& v : s2.vehicles) known.add_known(v);
  CalibrationBook known_too = known;
  for (const auto& r : solve_offline(s2.network.network, s2.passes, pc, known).sections)
    EXPECT_EQ(r.status, SectionStatus::insufficient_vehicles) << r.message;
  // ... unless two are enough.
  PipelineConfig two_passes = pc;
  two_passes.min_fast_path_passes = 2;
  const SolveReport rep3 = solve_offline(s2.network.network, s2.passes, two_passes, known_too);
  for (const auto& r : rep3.sections) EXPECT_EQ(r.status, SectionStatus::fast_path);

  // Outputs.
  const fs::path out = fs::temp_directory_path() / ("pipeline_outputs_" + std::to_string(::getpid()));
  fs::remove_all(out);
  write_solve_outputs(out, s.network.network, rep, book);
  std::ifstream in(out / "sections.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("section_id,road_id,direction,start_m,end_m,n_passes,n_vehicles,iri_m_per_km,iso8608_class", 0),
            0u);
  EXPECT_TRUE(fs::exists(out / "profiles" / "R1_fwd_1.csv"));
  EXPECT_TRUE(fs::exists(out / "plots" / "R1_fwd_1.svg"));
  EXPECT_TRUE(fs::exists(out / "vehicles.csv"));
  EXPECT_TRUE(fs::exists(out / "sections.geojson"));
  const RoadProfile p = read_profile_csv(out / "profiles" / "R1_fwd_1.csv");
  EXPECT_NEAR(p.start_m, 100.0, 1e-6);
  fs::remove_all(out);
}

TEST(Evaluation, SolveColumnsByHeaderNameAndIriFilteredCorrelation) {
  // sections.csv with its columns in another order (and an extra one): read by name.
  const fs::path dir = fs::temp_directory_path() / ("rf_eval_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "solve" / "profiles");
  fs::create_directories(dir / "truth");
  Iso8608Options o;
  o.start_m = -10.0;
  const RoadProfile truth = generate_iso8608_profile(Iso8608Class::B, 230.0, 0.02, 11, o);
  {
    std::ofstream t(dir / "truth" / "profile_R1_fwd.csv");
    t << "chainage_m,elevation_m\n";
    t.precision(12);
    for (std::size_t i = 0; i < truth.size(); ++i) t << truth.chainage_m(i) << ',' << truth.elevation_m[i] << '\n';
    std::ofstream p(dir / "solve" / "profiles" / "R1_fwd_1.csv");
    p << "chainage_m,elevation_m\n";
    p.precision(12);
    // The estimate reads its chainage 0.6 m short: truth(x + 0.6) = estimate(x).
    for (int i = 0; i <= 2000; ++i) p << 100.0 + 0.05 * i << ',' << truth.at(100.6 + 0.05 * i) << '\n';
    std::ofstream s(dir / "solve" / "sections.csv");
    s << "road_id,section_id,extra,end_m,start_m,direction,status\n";
    s << "R1,R1/fwd/1,x,200,100,fwd,solved\n";
  }
  const EvaluationSummary sum = evaluate_solve(dir / "solve", dir / "truth");
  ASSERT_EQ(sum.sections.size(), 1u);
  const SectionEvaluation& e = sum.sections[0];
  EXPECT_EQ(e.section_id, "R1/fwd/1");
  EXPECT_EQ(e.status, "solved");
  EXPECT_NEAR(e.iri_filtered_offset_m, 0.6, 1e-6);
  EXPECT_NEAR(e.iri_filtered_correlation, 1.0, 1e-6);
  EXPECT_NEAR(e.chainage_offset_m, 0.6, 1e-6);
  EXPECT_NEAR(sum.median_iri_filtered_correlation, 1.0, 1e-6);
  write_evaluation_csv(dir / "eval.csv", sum);
  std::ifstream in(dir / "eval.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_NE(header.find(",iri_filtered_correlation,iri_filtered_offset_m"), std::string::npos);
  // A header without a required column names it.
  std::ofstream(dir / "solve" / "sections.csv") << "section_id,road_id,start_m,end_m\nR1/fwd/1,R1,100,200\n";
  try {
    evaluate_solve(dir / "solve", dir / "truth");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& err) {
    EXPECT_NE(std::string(err.what()).find("'direction'"), std::string::npos) << err.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace roadfleet
