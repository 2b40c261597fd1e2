// campaign_matrix: accuracy of the pipeline on randomised campaigns (libs/campaign), the
// tuning set or the held-out set of config/studies/campaign_matrix.yaml.
//
// Per campaign: generate it in memory, solve it exactly as `fleetctl solve` does
// (solve_offline with the pipeline config, no vehicle known), evaluate every solved
// section against the truth (pipeline/evaluation.h: IRI error, IRI-filtered
// cross-correlation and its offset, the chainage datum error), and compare with the
// sections the passes should let it solve (campaign.h: expected_sections). Writes
//   OUT/sections.csv   one row per section solved or expected
//   OUT/summary.csv    per group: distributions of the measures
//   OUT/summary.md     the same as a markdown table (also printed), with the half-cars'
//                      wheelbase error (used vs true)
//   OUT/wheelbases.csv one row per half-car: true and used wheelbase
// Groups: all; SNR >= 30 with >= 6 vehicles; SNR 10 with >= 20 vehicles; per family.
// Datum error: |offset of the IRI-filtered correlation| against the GNSS bound
// sigma / sqrt(N), N the section's passes. Sections solved on less than --min-length (50 m,
// clipped at a road end) are counted but left out of the distributions.
#include <CLI/CLI.hpp>
#include <time.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <numeric>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "roadfleet/campaign/campaign.h"
#include "roadfleet/campaign/campaign_matrix.h"
#include "roadfleet/pipeline/evaluation.h"
#include "roadfleet/pipeline/known_vehicles.h"
#include "roadfleet/pipeline/pipeline_config.h"
#include "roadfleet/pipeline/section_solver.h"

namespace {

using namespace roadfleet;
namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Row {
  // Campaign
  std::string campaign_id;
  std::uint64_t seed = 0;
  std::string family, road_class, speed_mode, gnss_kind;
  double snr = 0, gnss_sigma_m = 0, gnss_tau_s = 0, gnss_rate_hz = 0;
  std::size_t vehicles = 0, passes = 0;
  // Section
  std::string section_id, direction, status, message;
  double reported_length_m = 0;  ///< of the stretch solved (clipped at road ends)
  bool expected = false;
  std::size_t section_passes = 0, section_vehicles = 0;
  double iri_estimate = kNaN, iri_true = kNaN, iri_signed_error = kNaN, band_correlation = kNaN;
  double rho = kNaN, offset_m = kNaN, datum_bound_m = kNaN, datum_ratio = kNaN;
  double objective = kNaN;  ///< the section's consensus J
  /// Mean over the section's passes of each pass profile's IRI (diagnosis: the gap to
  /// iri_estimate is what averaging the passes removes, noise and misalignment).
  double iri_pass_mean = kNaN;
  double iri_noise_fraction = kNaN;  // SectionResult::iri_noise_m_per_km over its iri_with_noise_m_per_km
  double iri_pass_power_ratio = kNaN;  // SectionResult::iri_pass_power_m_per_km over its iri_m_per_km
  double start_cost_ratio = kNaN;  ///< SectionResult::alternative_start_cost_ratio
  std::string wheel_restart_kept;  ///< SectionResult::wheel_restart_kept, "1"/"0" where a search ran
  // IRI interval (pipeline/iri_interval.h): the reported one and the bootstrap part alone.
  double iri_low = kNaN, iri_high = kNaN, iri_bootstrap_low = kNaN, iri_bootstrap_high = kNaN;
  std::string flags;          ///< ';'-separated
  bool at_junction = false;   ///< the section next to a junction on either road
  bool undriven = false;      ///< on a road nobody drives (must get no profile)
  bool covered() const { return iri_true >= iri_low && iri_true <= iri_high; }
  bool solved() const { return std::isfinite(iri_estimate); }
};

// One half-car's wheelbase: the truth and what the solve placed its rear axle with.
struct WheelbaseRow {
  std::string vehicle_id;
  double true_m = kNaN, used_m = kNaN;
  double error() const { return (used_m - true_m) / true_m; }
};

// One pass of a solved section: its map-matched chainage error (against the truth) and
// the registration offset the solve took off it; with the registration right, error -
// offset is the same for every pass of the section (its datum).
struct RegistrationRow {
  std::string section_id, pass_id, vehicle_id;
  double chainage_error_m = kNaN, offset_m = kNaN, correlation = kNaN;
};

struct CampaignRun {
  CampaignSpec spec;
  std::vector<Row> rows;
  std::vector<WheelbaseRow> wheelbases;
  std::vector<RegistrationRow> registrations;
  std::size_t passes = 0, expected = 0, solved_expected = 0, solved = 0;
  double generate_s = 0, solve_s = 0, evaluate_s = 0, cpu_s = 0;  ///< wall clock; cpu: this thread's CPU time (shared machines)
  std::string error;
};

double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Diagnosis runs: what to give the solver or change in the drawn campaign, so that the
// error left can be split between its causes.
struct Diagnosis {
  bool known_vehicles = false;   ///< the true vehicles (parameters, wheelbases) given
  std::size_t known_vehicle_count = 0;  ///< only the campaign's first N vehicles given (an operator's calibrated few)
  bool known_wheelbases = false; ///< only the true half-car wheelbases given
  bool truth_templates = false;  ///< the true half-cars are the search's start templates
  bool truth_registration = false;  ///< the passes registered with the true half-cars; the search not told them
  bool truth_start = false;      ///< the search also starts from the true half-cars (lower cost kept)
  double snr = kNaN;             ///< replaces the drawn SNR (inf: noise-free)
  double gnss_sigma_m = kNaN;    ///< replaces the drawn GNSS error
  double refine_min_band_snr = kNaN;  ///< replaces calibration_refine_min_band_snr (D22)
  bool wheelbases_only = false;  ///< the wheelbases placed (estimate, fleet check) only, no section solved
  bool registration_errors = false;  ///< OUT/registration.csv: each pass's chainage error and registration offset
};

CampaignRun run_campaign(const CampaignMatrixSpec& matrix, std::uint64_t seed, const PipelineConfig& given_config,
                         const fs::path& write_dir, const Diagnosis& diagnosis) {
  CampaignRun run;
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = thread_cpu_s();
  try {
    run.spec = draw_campaign(matrix, seed);
    if (!std::isnan(diagnosis.snr)) run.spec.snr_power_ratio = diagnosis.snr;
    if (!std::isnan(diagnosis.gnss_sigma_m)) run.spec.gnss.sigma_m = diagnosis.gnss_sigma_m;
    const CampaignSpec& s = run.spec;
    const Campaign campaign = generate_campaign(s);
    if (!write_dir.empty()) write_campaign(write_dir / s.campaign_id, campaign);
    const auto t1 = std::chrono::steady_clock::now();
    run.generate_s = std::chrono::duration<double>(t1 - t0).count();

    PipelineConfig config = given_config;
    if (!std::isnan(diagnosis.refine_min_band_snr)) config.calibration_refine_min_band_snr = diagnosis.refine_min_band_snr;
    CalibrationBook book = make_calibration_book(config);
    if (diagnosis.known_vehicles) add_known_vehicles(campaign.vehicles, book, config);
    else if (diagnosis.known_vehicle_count > 0)
      add_known_vehicles(std::span<const Vehicle>(campaign.vehicles)
                             .first(std::min(diagnosis.known_vehicle_count, campaign.vehicles.size())),
                         book, config);
    // The campaign's true half-cars, for the diagnoses that give them to one step.
    std::map<std::string, HalfCarParameters> truth;
    for (const Vehicle& v : campaign.vehicles)
      if (const auto* hc = std::get_if<HalfCarParameters>(&v.parameters)) truth[v.vehicle_id] = *hc;
    if (diagnosis.truth_templates) {
      config.consensus.half_car_start_templates.clear();
      for (const Vehicle& v : campaign.vehicles)
        if (truth.count(v.vehicle_id)) config.consensus.half_car_start_templates.push_back(truth.at(v.vehicle_id));
    }
    if (diagnosis.truth_registration) config.registration_half_car = truth;
    if (diagnosis.truth_start) config.alternative_start_half_car = truth;
    config.report_noise_iri = true;  // the CSV's iri_noise_fraction
    if (diagnosis.known_wheelbases)
      for (const auto& [id, hc] : truth) config.wheelbase_m[id] = hc.wheelbase_m();
    SolveReport report;
    if (diagnosis.wheelbases_only) segment_passes(campaign.network.network, campaign.passes, config, report);
    else report = solve_offline(campaign.network.network, campaign.passes, config, book);
    const auto t2 = std::chrono::steady_clock::now();
    run.solve_s = std::chrono::duration<double>(t2 - t1).count();
    if (diagnosis.registration_errors) {
      // The segments the solve cut (the same segmentation, run again), against the truth.
      PipelineConfig c2 = config;
      SolveReport r2;
      const auto by_section = segment_passes(campaign.network.network, campaign.passes, c2, r2);
      std::map<std::string, const PassTruth*> truth_of;
      for (const PassTruth& t : campaign.pass_truths) truth_of[t.pass_id] = &t;
      for (const SectionResult& sr : report.sections) {
        const auto segs = by_section.find(sr.section.section_id);
        if (segs == by_section.end() || !sr.has_profile()) continue;
        for (const PassAlignment& a : sr.alignments) {
          const auto seg = std::find_if(segs->second.begin(), segs->second.end(),
                                        [&](const PassSegment& x) { return x.pass_id == a.pass_id; });
          const auto t = truth_of.find(a.pass_id);
          if (seg == segs->second.end() || t == truth_of.end()) continue;
          run.registrations.push_back(
              {sr.section.section_id, a.pass_id, a.vehicle_id,
               chainage_error_m(seg->front_chainage_m, t->second->route_chainage_m, seg->first_sample), a.offset_m,
               a.correlation});
        }
      }
    }
    for (const Vehicle& v : campaign.vehicles)
      if (const auto* hc = std::get_if<HalfCarParameters>(&v.parameters))
        if (const auto used = report.wheelbase_m.find(v.vehicle_id); used != report.wheelbase_m.end())
          run.wheelbases.push_back({v.vehicle_id, hc->wheelbase_m(), used->second});

    Row base;
    base.campaign_id = s.campaign_id;
    base.seed = s.seed;
    base.family = std::string(to_string(s.family));
    base.road_class = to_string(s.road_class);
    base.speed_mode = std::string(to_string(s.speed_mode));
    base.gnss_kind = std::string(to_string(s.gnss.kind));
    base.snr = s.snr_power_ratio;
    base.gnss_sigma_m = s.gnss.sigma_m;
    base.gnss_tau_s = s.gnss.tau_s;
    base.gnss_rate_hz = s.gnss.rate_hz;
    base.vehicles = s.vehicles;
    base.passes = run.passes = campaign.passes.size();

    std::map<std::string, ExpectedSection> expected;
    for (const auto& e : expected_sections(campaign, config.min_distinct_vehicles, config.min_coverage_margin_m,
                                           config.road_end_allowance_m))
      expected.emplace(e.section_id, e);
    run.expected = expected.size();
    // Sections next to the junction: R1's last and R2's first, both directions.
    std::set<std::string> junction_sections;
    if (s.network)
      for (TravelDirection d : {TravelDirection::forward, TravelDirection::reverse})
        for (const std::string road : {"R1", "R2"}) {
          const auto secs = campaign.network.network.sections(*campaign.network.network.find(road), d);
          junction_sections.insert(road == "R1" ? secs.back().section_id : secs.front().section_id);
        }
    std::set<std::string> seen;
    for (const SectionResult& r : report.sections) {
      const bool is_expected = expected.count(r.section.section_id) > 0;
      if (!r.has_profile() && !is_expected) continue;
      Row row = base;
      row.section_id = r.section.section_id;
      row.direction = std::string(to_string(r.section.direction));
      row.status = to_string(r.status);
      row.message = r.message;
      std::replace_if(row.message.begin(), row.message.end(), [](char c) { return c == ',' || c == '\n' || c == '"'; }, ';');
      row.expected = is_expected;
      row.section_passes = r.n_passes;
      row.section_vehicles = r.n_vehicles;
      row.objective = r.objective;
      row.reported_length_m = r.reported_end_m() - r.reported_start_m();
      row.at_junction = junction_sections.count(row.section_id) > 0;
      row.undriven = std::count(campaign.undriven_roads.begin(), campaign.undriven_roads.end(), r.section.road_id) > 0;
      row.iri_low = r.iri_interval.low_m_per_km;
      row.iri_high = r.iri_interval.high_m_per_km;
      row.iri_bootstrap_low = r.iri_interval.bootstrap_low_m_per_km;
      row.iri_bootstrap_high = r.iri_interval.bootstrap_high_m_per_km;
      for (const auto& f : r.flags) row.flags += (row.flags.empty() ? "" : ";") + f;
      seen.insert(row.section_id);
      if (r.has_profile()) {
        const LaneTruth* truth = campaign.truth(r.section.road_id, r.section.direction);
        if (!truth) throw std::runtime_error("no truth for " + r.section.section_id);
        const SectionEvaluation e = evaluate_profile(r.section.section_id, r.chainage_m, r.elevation_m, truth->profile,
                                                     r.section.direction == TravelDirection::reverse);
        row.iri_estimate = e.iri_estimate_m_per_km;
        row.iri_true = e.iri_true_m_per_km;
        row.iri_signed_error = (e.iri_estimate_m_per_km - e.iri_true_m_per_km) / e.iri_true_m_per_km;
        row.band_correlation = e.band_correlation;
        row.rho = e.iri_filtered_correlation;
        row.offset_m = e.iri_filtered_offset_m;
        row.datum_bound_m = s.gnss.sigma_m / std::sqrt(static_cast<double>(std::max<std::size_t>(1, r.n_passes)));
        row.datum_ratio = std::abs(row.offset_m) / row.datum_bound_m;
        double sum = 0;
        for (const auto& p : r.pass_profiles_m)
          sum += iri_in_direction(r.chainage_m, p, r.section.direction == TravelDirection::reverse);
        row.start_cost_ratio = r.alternative_start_cost_ratio;
        if (r.status == SectionStatus::solved) row.wheel_restart_kept = r.wheel_restart_kept ? "1" : "0";
        if (!r.pass_profiles_m.empty()) row.iri_pass_mean = sum / static_cast<double>(r.pass_profiles_m.size());
        row.iri_noise_fraction = r.iri_noise_m_per_km / r.iri_with_noise_m_per_km;
        row.iri_pass_power_ratio = r.iri_pass_power_m_per_km / r.iri_m_per_km;
        ++run.solved;
        run.solved_expected += is_expected;
      }
      run.rows.push_back(row);
    }
    for (const auto& [id, e] : expected) {
      if (seen.count(id)) continue;
      Row row = base;
      row.section_id = id;
      row.direction = id.find("/rev/") != std::string::npos ? "rev" : "fwd";
      row.status = "not_attempted";
      row.expected = true;
      row.at_junction = junction_sections.count(id) > 0;
      row.section_passes = e.passes;
      row.section_vehicles = e.vehicles;
      if (const auto sec = campaign.network.network.find_section(id)) row.reported_length_m = sec->length_m();
      run.rows.push_back(row);
    }
    run.evaluate_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t2).count();
  } catch (const std::exception& e) {
    run.error = e.what();
  }
  run.cpu_s = thread_cpu_s() - cpu0;
  return run;
}

// Quantile (linear between order statistics); NaN when empty.
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (pos - static_cast<double>(i)) * (v[j] - v[i]);
}

struct GroupSummary {
  std::string group;
  std::size_t campaigns = 0, failed = 0, expected = 0, solved_expected = 0, solved = 0;
  std::size_t short_solved = 0;  ///< solved on less than min_length_m: not in the distributions
  double iri_err_median = kNaN, iri_err_p90 = kNaN, iri_err_worst = kNaN, iri_bias = kNaN;
  double rho_median = kNaN, rho_p10 = kNaN, rho_worst = kNaN, rho_accurate_fraction = kNaN;
  double datum_ratio_median = kNaN, datum_ratio_p90 = kNaN;
  /// IRI interval: share of sections whose true IRI lies in it, and the median width / IRI.
  double interval_coverage = kNaN, interval_width_median = kNaN;
  std::size_t junction_expected = 0, junction_solved = 0;  ///< sections next to a junction
  std::size_t undriven_solved = 0;  ///< sections of roads nobody drives that got a profile (must be 0)
};

GroupSummary summarise_group(const std::string& name, const std::vector<const CampaignRun*>& runs,
                              double min_length_m) {
  GroupSummary g;
  g.group = name;
  std::vector<double> abs_err, err, rho, ratio, width;
  std::size_t covered = 0, with_interval = 0;
  for (const CampaignRun* r : runs) {
    ++g.campaigns;
    if (!r->error.empty()) {
      ++g.failed;
      continue;
    }
    g.expected += r->expected;
    g.solved_expected += r->solved_expected;
    g.solved += r->solved;
    for (const Row& row : r->rows) {
      if (row.at_junction && row.expected) {
        ++g.junction_expected;
        g.junction_solved += row.solved();
      }
      if (!row.solved()) continue;
      g.undriven_solved += row.undriven;
      if (row.reported_length_m < min_length_m) {
        ++g.short_solved;
        continue;
      }
      abs_err.push_back(std::abs(row.iri_signed_error));
      err.push_back(row.iri_signed_error);
      rho.push_back(row.rho);
      ratio.push_back(row.datum_ratio);
      if (std::isfinite(row.iri_low) && std::isfinite(row.iri_high)) {
        ++with_interval;
        covered += row.covered();
        width.push_back((row.iri_high - row.iri_low) / row.iri_estimate);
      }
    }
  }
  if (with_interval) {
    g.interval_coverage = static_cast<double>(covered) / static_cast<double>(with_interval);
    g.interval_width_median = quantile(width, 0.5);
  }
  if (!err.empty()) {
    g.iri_err_median = quantile(abs_err, 0.5);
    g.iri_err_p90 = quantile(abs_err, 0.9);
    g.iri_err_worst = *std::max_element(abs_err.begin(), abs_err.end());
    g.iri_bias = std::accumulate(err.begin(), err.end(), 0.0) / static_cast<double>(err.size());
    g.rho_median = quantile(rho, 0.5);
    g.rho_p10 = quantile(rho, 0.1);
    g.rho_worst = *std::min_element(rho.begin(), rho.end());
    g.rho_accurate_fraction =
        static_cast<double>(std::count_if(rho.begin(), rho.end(), [](double x) { return x >= 0.90; })) /
        static_cast<double>(rho.size());
    g.datum_ratio_median = quantile(ratio, 0.5);
    g.datum_ratio_p90 = quantile(ratio, 0.9);
  }
  return g;
}

std::string fmt(double v, const char* f = "%.3f") {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
std::string pct(double v) { return fmt(100 * v, "%.1f%%"); }

constexpr const char* kSectionsCsvHeader =
    "campaign_id,seed,family,road_class,speed_mode,snr_power_ratio,gnss_kind,gnss_sigma_m,gnss_tau_s,gnss_rate_hz,"
    "n_vehicles,n_passes,section_id,direction,reported_length_m,status,expected,section_passes,section_vehicles,iri_estimate_m_per_km,"
    "iri_true_m_per_km,iri_signed_error,band_correlation,iri_filtered_correlation,iri_filtered_offset_m,"
    "datum_bound_m,datum_error_over_bound,objective,iri_low_m_per_km,iri_high_m_per_km,iri_bootstrap_low_m_per_km,"
    "iri_bootstrap_high_m_per_km,iri_in_interval,flags,at_junction,iri_pass_mean_m_per_km,start_cost_ratio,wheel_restart_kept,iri_noise_fraction,iri_pass_power_ratio,message\n";

void write_rows(std::ostream& o, const CampaignRun& r) {
  o.precision(6);
  for (const Row& x : r.rows)
    o << x.campaign_id << ',' << x.seed << ',' << x.family << ',' << x.road_class << ',' << x.speed_mode << ','
      << x.snr << ',' << x.gnss_kind << ',' << x.gnss_sigma_m << ',' << x.gnss_tau_s << ',' << x.gnss_rate_hz << ','
      << x.vehicles << ',' << x.passes << ',' << x.section_id << ',' << x.direction << ',' << x.reported_length_m << ',' << x.status << ','
      << (x.expected ? 1 : 0) << ',' << x.section_passes << ',' << x.section_vehicles << ',' << x.iri_estimate << ','
      << x.iri_true << ',' << x.iri_signed_error << ',' << x.band_correlation << ',' << x.rho << ',' << x.offset_m
      << ',' << x.datum_bound_m << ',' << x.datum_ratio << ',' << x.objective << ',' << x.iri_low << ','
      << x.iri_high << ',' << x.iri_bootstrap_low << ',' << x.iri_bootstrap_high << ','
      << (x.solved() ? (x.covered() ? "1" : "0") : "") << ',' << x.flags << ',' << (x.at_junction ? 1 : 0) << ',' << x.iri_pass_mean << ',' << x.start_cost_ratio << ','
      << x.wheel_restart_kept << ',' << x.iri_noise_fraction << ',' << x.iri_pass_power_ratio << ',' << x.message << '\n';
}

// A CSV file of the outputs, its header written; throws naming the file if it cannot be.
std::ofstream open_csv(const fs::path& path, std::string_view header) {
  std::ofstream o(path);
  if (!o) throw std::runtime_error(path.string() + ": cannot write");
  o << header;
  return o;
}

void write_sections_csv(const fs::path& path, const std::vector<CampaignRun>& runs) {
  std::ofstream o = open_csv(path, kSectionsCsvHeader);
  for (const auto& r : runs) write_rows(o, r);
}

// OUT/wheelbases.csv: every half-car's true and used wheelbase.
void write_wheelbases_csv(const fs::path& path, const std::vector<CampaignRun>& runs) {
  std::ofstream o =
      open_csv(path, "campaign_id,seed,family,snr,vehicle_id,true_wheelbase_m,used_wheelbase_m,relative_error\n");
  for (const auto& r : runs)
    for (const WheelbaseRow& w : r.wheelbases)
      o << r.spec.campaign_id << ',' << r.spec.seed << ',' << to_string(r.spec.family) << ','
        << fmt(r.spec.snr_power_ratio, "%g") << ',' << w.vehicle_id << ',' << fmt(w.true_m, "%.4f") << ','
        << fmt(w.used_m, "%.4f") << ',' << fmt(w.error(), "%.5f") << '\n';
}

// OUT/registration.csv (--registration-errors).
void write_registration_csv(const fs::path& path, const std::vector<CampaignRun>& runs) {
  std::ofstream o = open_csv(path, "campaign_id,family,snr,section_id,pass_id,vehicle_id,chainage_error_m,offset_m,correlation\n");
  for (const auto& r : runs)
    for (const RegistrationRow& g : r.registrations)
      o << r.spec.campaign_id << ',' << to_string(r.spec.family) << ',' << fmt(r.spec.snr_power_ratio, "%g") << ','
        << g.section_id << ',' << g.pass_id << ',' << g.vehicle_id << ',' << fmt(g.chainage_error_m, "%.4f") << ','
        << fmt(g.offset_m, "%.4f") << ',' << fmt(g.correlation, "%.3f") << '\n';
}

// "wheelbase error over N half-cars: median |e| .., p90 .., worst .., mean signed .."
std::string wheelbase_summary(const std::vector<CampaignRun>& runs) {
  std::vector<double> abs_error;
  double sum = 0;
  for (const auto& r : runs)
    for (const WheelbaseRow& w : r.wheelbases) {
      abs_error.push_back(std::abs(w.error()));
      sum += w.error();
    }
  if (abs_error.empty()) return "no half-car wheelbases";
  return "wheelbase used vs true over " + std::to_string(abs_error.size()) + " half-cars: |error| median " +
         fmt(100 * quantile(abs_error, 0.5), "%.1f") + " %, p90 " + fmt(100 * quantile(abs_error, 0.9), "%.1f") +
         " %, worst " + fmt(100 * quantile(abs_error, 1.0), "%.1f") + " %, mean signed " +
         fmt(100 * sum / static_cast<double>(abs_error.size()), "%+.1f") + " %";
}

std::string summary_markdown(const std::vector<GroupSummary>& groups) {
  std::ostringstream o;
  o << "| group | campaigns (failed) | solved / expected | solved total (short) | IRI err median | p90 | worst | IRI bias "
       "| rho median | p10 | worst | rho>=0.90 | datum/(σ/√N) median | p90 | 90 % interval holds truth | width median "
       "| junction sections solved / expected | undriven with profile |\n";
  o << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& g : groups)
    o << "| " << g.group << " | " << g.campaigns << " (" << g.failed << ") | " << g.solved_expected << " / "
      << g.expected << " | " << g.solved << " (" << g.short_solved << ") | " << pct(g.iri_err_median) << " | " << pct(g.iri_err_p90) << " | "
      << pct(g.iri_err_worst) << " | " << fmt(100 * g.iri_bias, "%+.1f%%") << " | " << fmt(g.rho_median) << " | "
      << fmt(g.rho_p10) << " | " << fmt(g.rho_worst) << " | " << pct(g.rho_accurate_fraction) << " | "
      << fmt(g.datum_ratio_median, "%.2f") << " | " << fmt(g.datum_ratio_p90, "%.2f") << " | "
      << pct(g.interval_coverage) << " | " << pct(g.interval_width_median) << " | " << g.junction_solved << " / "
      << g.junction_expected << " | " << g.undriven_solved << " |\n";
  return o.str();
}

void write_summary_csv(const fs::path& path, const std::vector<GroupSummary>& groups) {
  std::ofstream o = open_csv(path,
      "group,campaigns,failed,expected_sections,solved_expected,solved_sections,short_solved_sections,iri_abs_error_median,"
      "iri_abs_error_p90,iri_abs_error_worst,iri_signed_error_mean,rho_median,rho_p10,rho_worst,rho_accurate_fraction,"
      "datum_ratio_median,datum_ratio_p90,interval_coverage,interval_width_median,junction_solved,junction_expected,undriven_solved\n");
  o.precision(6);
  for (const auto& g : groups)
    o << '"' << g.group << '"' << ',' << g.campaigns << ',' << g.failed << ',' << g.expected << ',' << g.solved_expected << ','
      << g.solved << ',' << g.short_solved << ',' << g.iri_err_median << ',' << g.iri_err_p90 << ',' << g.iri_err_worst << ',' << g.iri_bias
      << ',' << g.rho_median << ',' << g.rho_p10 << ',' << g.rho_worst << ',' << g.rho_accurate_fraction << ','
      << g.datum_ratio_median << ',' << g.datum_ratio_p90 << ',' << g.interval_coverage << ','
      << g.interval_width_median << ',' << g.junction_solved << ',' << g.junction_expected << ','
      << g.undriven_solved << '\n';
}

struct Args {
  std::string config = "config/studies/campaign_matrix.yaml";
  std::string pipeline_config = "config/pipeline.yaml";
  std::string set = "tune";
  std::string out;
  std::size_t only = 0;
  unsigned threads = 2;
  double min_length_m = 50.0;
  bool write_campaigns = false;
  bool check = false;
  double max_median_error = kNaN;  ///< --check: the "all" group's median IRI error must not exceed this
  double max_abs_bias = kNaN;      ///< --check: nor its |signed bias| this
  std::vector<std::uint64_t> seeds;  ///< instead of the set's
  Diagnosis diagnosis;
};

int run(const Args& a) {
  const CampaignMatrixSpec matrix = load_campaign_matrix(a.config);
  PipelineConfig config = load_pipeline_config(a.pipeline_config);
  std::vector<std::uint64_t> seeds = a.set == "heldout" ? matrix.heldout_seeds : matrix.tuning_seeds;
  if (!a.seeds.empty()) seeds = a.seeds;
  if (seeds.empty()) throw std::runtime_error(a.config + ": no " + a.set + " seeds");
  if (a.only > 0 && a.only < seeds.size()) seeds.resize(a.only);
  const fs::path out = a.out.empty() ? fs::path("out/campaign_matrix") / a.set : fs::path(a.out);
  fs::create_directories(out);
  const fs::path write_dir = a.write_campaigns ? out / "campaigns" : fs::path();

  std::vector<CampaignRun> runs(seeds.size());
  // Rows also go to OUT/sections.partial.csv as each campaign finishes (a long run that is
  // stopped keeps what it did); OUT/sections.csv is written in seed order at the end.
  std::ofstream partial(out / "sections.partial.csv");
  partial << kSectionsCsvHeader << std::flush;
  std::atomic<std::size_t> next{0};
  std::mutex print;
  const auto t0 = std::chrono::steady_clock::now();
  const auto worker = [&] {
    for (std::size_t i = next++; i < seeds.size(); i = next++) {
      runs[i] = run_campaign(matrix, seeds[i], config, write_dir, a.diagnosis);
      const CampaignRun& r = runs[i];
      const std::lock_guard lock(print);
      write_rows(partial, r);
      partial.flush();
      if (!r.error.empty()) {
        std::printf("%-5s seed %-4llu FAILED: %s\n", r.spec.campaign_id.c_str(),
                    static_cast<unsigned long long>(seeds[i]), r.error.c_str());
      } else {
        const CampaignSpec& s = r.spec;
        std::printf("%-5s %-15s class %s %4.0f m%s %-11s SNR %-4g %2zu veh %3zu passes GNSS %s %.1f m %4.1f s %2g Hz: "
                    "%zu/%zu expected solved (%zu total); generate %.1f s, solve %.1f s, evaluate %.1f s (CPU %.1f s)\n",
                    s.campaign_id.c_str(), std::string(to_string(s.family)).c_str(), to_string(s.road_class).c_str(),
                    s.road_length_m, s.network ? "+net" : "    ", std::string(to_string(s.speed_mode)).c_str(),
                    s.snr_power_ratio, s.vehicles, r.passes,
                    s.gnss.kind == GnssErrorKind::white ? "white" : "GM", s.gnss.sigma_m, s.gnss.tau_s, s.gnss.rate_hz,
                    r.solved_expected, r.expected, r.solved, r.generate_s, r.solve_s, r.evaluate_s, r.cpu_s);
      }
      std::fflush(stdout);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned k = 0; k < std::max(1u, a.threads); ++k) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double cpu_s = 0;
  for (const auto& r : runs) cpu_s += r.cpu_s;

  std::vector<const CampaignRun*> all, good_snr, poor_snr, network;
  std::map<std::string, std::vector<const CampaignRun*>> by_family;
  for (const auto& r : runs) {
    all.push_back(&r);
    if (r.spec.snr_power_ratio >= 30 && r.spec.vehicles >= 6) good_snr.push_back(&r);
    if (r.spec.snr_power_ratio <= 10 && r.spec.vehicles >= 20) poor_snr.push_back(&r);
    if (r.spec.network) network.push_back(&r);
    by_family[std::string(to_string(r.spec.family))].push_back(&r);
  }
  const double l = a.min_length_m;
  std::vector<GroupSummary> groups{summarise_group("all", all, l),
                                   summarise_group("SNR>=30, >=6 vehicles", good_snr, l),
                                   summarise_group("SNR 10, >=20 vehicles", poor_snr, l),
                                   summarise_group("networks (junction, undriven road)", network, l)};
  for (const auto& [family, rs] : by_family) groups.push_back(summarise_group("family " + family, rs, l));

  write_sections_csv(out / "sections.csv", runs);
  write_summary_csv(out / "summary.csv", groups);
  write_wheelbases_csv(out / "wheelbases.csv", runs);
  if (a.diagnosis.registration_errors) write_registration_csv(out / "registration.csv", runs);
  const std::string md = summary_markdown(groups) + "\n" + wheelbase_summary(runs) + " (OUT/wheelbases.csv)\n";
  {
    std::ofstream o(out / "summary.md");
    o << "# Campaign matrix, " << a.set << " set (" << runs.size() << " campaigns)\n\n" << md;
    o << "\nIRI error |est - true| / true per section (bias: mean of the signed error); rho: IRI-filtered "
         "cross-correlation (>= 0.90 accurate); datum: |rho's offset| / (GNSS sigma / sqrt(section passes)); "
         "interval: share of sections whose true IRI lies in the reported 90 % interval, and its median width / IRI "
         "(pipeline/iri_interval.h); junction: expected sections next to a junction (R1's last, R2's first) solved. "
         "Distributions over sections solved on >= "
      << fmt(a.min_length_m, "%.0f") << " m; (short): solved on less.\n";
    o << "\nTotal " << fmt(total_s, "%.0f") << " s wall on " << a.threads << " thread(s), " << fmt(cpu_s, "%.0f")
      << " s CPU.\n";
  }
  std::printf("\n%s\n%zu campaign(s) in %.0f s wall on %u thread(s), %.0f s CPU (%.1f s per campaign); outputs in %s\n",
              md.c_str(), runs.size(), total_s, a.threads, cpu_s, cpu_s / static_cast<double>(runs.size()),
              out.string().c_str());

  if (a.check) {
    // Sanity only (targets come with the method): something solved, finite figures.
    const GroupSummary& g = groups.front();
    const bool ok = g.solved > 0 && g.failed == 0 && std::isfinite(g.iri_err_median) && std::isfinite(g.rho_median) &&
                    std::isfinite(g.datum_ratio_median) && fs::exists(out / "summary.md") &&
                    fs::exists(out / "summary.csv");
    const bool within = !(g.iri_err_median > a.max_median_error) && !(std::abs(g.iri_bias) > a.max_abs_bias);
    if (ok && !within) {
      std::fprintf(stderr, "campaign_matrix --check: IRI error median %s (limit %s), bias %s (limit +-%s)\n",
                   pct(g.iri_err_median).c_str(), pct(a.max_median_error).c_str(), pct(g.iri_bias).c_str(),
                   pct(a.max_abs_bias).c_str());
      return 1;
    }
    if (!ok) {
      std::fprintf(stderr, "campaign_matrix --check: failed (solved %zu, failed campaigns %zu, medians %s/%s/%s)\n",
                   g.solved, g.failed, fmt(g.iri_err_median).c_str(), fmt(g.rho_median).c_str(),
                   fmt(g.datum_ratio_median).c_str());
      return 1;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  CLI::App app{"Accuracy of the pipeline on the randomised campaigns of the campaign matrix"};
  app.add_option("--config", a.config, "campaign matrix YAML")->check(CLI::ExistingFile)->capture_default_str();
  app.add_option("--pipeline-config", a.pipeline_config, "pipeline YAML, as fleetctl solve --config")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  app.add_option("--set", a.set, "seed set")->check(CLI::IsMember({"tune", "heldout"}))->capture_default_str();
  app.add_option("--out", a.out, "output directory (default out/campaign_matrix/<set>)");
  app.add_option("--only", a.only, "first N campaigns of the set only");
  app.add_option("--threads", a.threads, "campaigns run in parallel")->capture_default_str();
  app.add_option("--min-length", a.min_length_m,
                 "sections solved on a shorter stretch (road ends) are counted, not in the distributions")
      ->capture_default_str();
  app.add_flag("--write-campaigns", a.write_campaigns, "also write each campaign to OUT/campaigns/<id> (fleetctl solve input)");
  app.add_option("--seeds", a.seeds, "these seeds instead of the set's (diagnosis)");
  app.add_flag("--known-vehicles", a.diagnosis.known_vehicles,
               "diagnosis: give the solver the true vehicles (parameters and wheelbases)");
  app.add_option("--known-vehicle-count", a.diagnosis.known_vehicle_count,
                 "give the solver the true vehicles of the campaign's first N only (calibrated by the operator)");
  app.add_flag("--known-wheelbases", a.diagnosis.known_wheelbases,
               "diagnosis: give the solver the true half-car wheelbases only");
  app.add_flag("--registration-errors", a.diagnosis.registration_errors,
               "diagnosis: OUT/registration.csv, each solved pass's map-matched chainage error and registration offset");
  app.add_flag("--wheelbases-only", a.diagnosis.wheelbases_only,
               "diagnosis: place the wheelbases (estimate, fleet check) and report their errors; no section solved");
  app.add_flag("--truth-templates", a.diagnosis.truth_templates,
               "diagnosis: the true half-cars replace the search's start templates");
  app.add_flag("--truth-registration", a.diagnosis.truth_registration,
               "diagnosis: the passes are registered with the true half-cars before the search, which is not told them");
  app.add_flag("--truth-start", a.diagnosis.truth_start,
               "diagnosis: the half-car search also starts from the true half-cars and keeps the lower cost");
  app.add_option("--snr", a.diagnosis.snr, "diagnosis: replace every campaign's SNR (inf: noise-free)");
  app.add_option("--refine-min-band-snr", a.diagnosis.refine_min_band_snr,
                 "replaces the pipeline's calibration_refine_min_band_snr (D22; 50 switches the continuation on)");
  app.add_option("--gnss-sigma", a.diagnosis.gnss_sigma_m, "diagnosis: replace every campaign's GNSS error (m)");
  app.add_flag("--check", a.check, "exit 1 unless sections were solved and the figures are finite");
  app.add_option("--max-median-error", a.max_median_error, "--check: limit on the median IRI error (fraction)");
  app.add_option("--max-abs-bias", a.max_abs_bias, "--check: limit on |IRI bias| (fraction)");
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::warn);
  try {
    return run(a);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "campaign_matrix: %s\n", e.what());
    return 3;
  }
}
