// campaign_study: one simulated campaign through the offline pipeline (what `fleetctl
// solve` runs), judged against its truth section by section. For sweeping the scenario
// (noise, GNSS error, fleet) and the pipeline's settings one run at a time; the
// acceptance tests (libs/pipeline/tests) assert the default campaign's figures.
//
//   campaign_study [--scenario FILE] [--pipeline FILE] [overrides] [--out eval.csv]
//
// Per section: status, passes, vehicles, band error and correlation in 0.5-30 m, IRI
// estimate / truth / error, solve time, chainage error (the best shift within +-3 m) and
// the correlation there, each pass's alignment offset (and correlation); the per-pass
// mean IRI and band error show what the consensus gains over single passes.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <span>
#include <optional>
#include <string>
#include <vector>

#include "roadfleet/pipeline/evaluation.h"
#include "roadfleet/pipeline/pipeline_config.h"
#include "roadfleet/pipeline/section_solver.h"
#include "roadfleet/scenario/scenario.h"

using namespace roadfleet;

namespace {

// Evaluation of a solved section against the truth of its lane.
SectionEvaluation evaluate(const Scenario& s, const SectionResult& r, std::span<const double> elevation_m) {
  return evaluate_profile(r.section.section_id, r.chainage_m, elevation_m, true_profile(s, r.section.direction),
                          r.section.direction == TravelDirection::reverse);
}

void print_section(const Scenario& s, const SectionEvaluation& e, const SectionResult& r) {
  double iri_pass = 0, band_pass = 0;
  for (const auto& pp : r.pass_profiles_m) {
    const auto ep = evaluate(s, r, pp);
    iri_pass += ep.iri_estimate_m_per_km / static_cast<double>(r.pass_profiles_m.size());
    band_pass += ep.band_error / static_cast<double>(r.pass_profiles_m.size());
  }
  std::string offsets;
  for (const auto& a : r.alignments) {
    char buf[48];
    std::snprintf(buf, sizeof buf, " %+.2f(%.2f)", a.offset_m, a.correlation);
    offsets += buf;
  }
  std::printf("%-12s %-22s %3zu %3zu  %6.3f %6.3f  %6.3f %6.3f %5.1f%%  %5.1fs  %+5.2fm %6.3f  per pass: IRI %.3f band %.3f\n"
              "             offsets%s\n",
              e.section_id.c_str(), e.status.c_str(), r.n_passes, r.n_vehicles, e.band_error, e.band_correlation,
              e.iri_estimate_m_per_km, e.iri_true_m_per_km, 100 * e.iri_error, r.solve_seconds, e.chainage_offset_m,
              e.shifted_band_correlation, iri_pass, band_pass, offsets.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Simulate a campaign, solve it offline and judge every section against the truth"};
  std::string scenario_file, pipeline_file, out;
  app.add_option("--scenario", scenario_file, "scenario YAML (fleetctl simulate's); default: built-in 1 km campaign")
      ->check(CLI::ExistingFile);
  app.add_option("--pipeline", pipeline_file, "pipeline YAML (config/pipeline.yaml); default: built-in")
      ->check(CLI::ExistingFile);
  app.add_option("--out", out, "write the per-section evaluation as CSV");
  // Overrides of single settings, applied after the files.
  std::optional<double> snr, gps_error_m, shortest_m, calibration_m;
  std::optional<std::size_t> vehicles, reverse_passes, calibrate_sections;
  std::optional<std::uint64_t> seed;
  std::optional<int> ce_generations;
  bool sprung_mass = false, known_vehicles = false, no_alignment = false, no_fast_path = false;
  app.add_option("--snr", snr, "sensor SNR, power ratio (Eq. 34-35)");
  app.add_option("--gps-error-m", gps_error_m, "std of each horizontal GPS coordinate");
  app.add_option("--vehicles", vehicles, "fleet size");
  app.add_option("--reverse-passes", reverse_passes, "passes per vehicle in the reverse direction");
  app.add_option("--seed", seed, "scenario seed");
  app.add_flag("--sprung-mass", sprung_mass, "sprung-mass vehicles instead of half-cars");
  app.add_flag("--known-vehicles", known_vehicles, "give the solver the true vehicle parameters");
  app.add_option("--shortest-wavelength-m", shortest_m, "profile band limit");
  app.add_option("--calibration-wavelength-m", calibration_m, "band limit of the parameter search");
  app.add_option("--ce-generations", ce_generations, "Cross-Entropy generations before the improved refinement");
  app.add_option("--calibrate-sections", calibrate_sections, "sections each vehicle is calibrated on");
  app.add_flag("--no-alignment", no_alignment, "no cross-correlation registration of the passes");
  app.add_flag("--no-fast-path", no_fast_path, "solve every section by consensus");
  CLI11_PARSE(app, argc, argv);

  try {
    ScenarioConfig sc = scenario_file.empty() ? ScenarioConfig{} : load_scenario_config(scenario_file);
    PipelineConfig pc = pipeline_file.empty() ? PipelineConfig{} : load_pipeline_config(pipeline_file);
    if (snr) sc.snr_power_ratio = *snr;
    if (gps_error_m) sc.gps_error_m = *gps_error_m;
    if (vehicles) sc.vehicles = *vehicles;
    if (reverse_passes) sc.reverse_passes_per_vehicle = *reverse_passes;
    if (seed) sc.seed = *seed;
    if (sprung_mass) sc.model = VehicleModel::sprung_mass;
    if (shortest_m) pc.shortest_wavelength_m = *shortest_m;
    if (calibration_m) pc.calibration_shortest_wavelength_m = *calibration_m;
    if (ce_generations) pc.consensus.improved_ce_generations = *ce_generations;
    if (calibrate_sections) pc.calibrate_sections = *calibrate_sections;
    if (no_alignment) pc.alignment.enabled = false;
    if (no_fast_path) pc.fast_path = false;

    const Scenario s = simulate_scenario(sc);
    CalibrationBook book = make_calibration_book(pc);
    if (known_vehicles)
      for (const auto& v : s.vehicles) book.add_known(v);
    const SolveReport rep = solve_offline(s.network.network, s.passes, pc, book);
    for (const auto& w : rep.warnings) std::printf("warning: %s\n", w.c_str());

    std::vector<SectionEvaluation> evaluations;
    std::vector<const SectionResult*> solved;  // parallel to evaluations
    for (const auto& r : rep.sections) {
      if (r.status == SectionStatus::insufficient_vehicles) {  // not published: not an accuracy miss
        std::printf("%-12s not solved: %s\n", r.section.section_id.c_str(), r.message.c_str());
        continue;
      }
      SectionEvaluation e;
      if (r.has_profile()) {
        e = evaluate(s, r, r.elevation_m);
        e.status = to_string(r.status);
      } else {
        e.section_id = r.section.section_id;
        e.status = std::string(to_string(r.status)) + " " + r.message;
      }
      evaluations.push_back(std::move(e));
      solved.push_back(&r);
    }
    const EvaluationSummary sum = summarise(evaluations);
    std::printf("%-12s %-22s %3s %3s  %6s %6s  %6s %6s %6s  %6s  %6s %6s\n", "section", "status", "pas", "veh",
                "band", "corr", "IRI", "true", "err", "solve", "chain", "corr@");
    for (std::size_t k = 0; k < evaluations.size(); ++k)
      if (solved[k]->has_profile()) print_section(s, evaluations[k], *solved[k]);
    std::printf("median/worst: band err %.3f/%.3f corr %.3f/%.3f IRI err %.1f/%.1f %%, %zu without profile (%.1f s)\n",
                sum.median_band_error, sum.worst_band_error, sum.median_band_correlation, sum.worst_band_correlation,
                100 * sum.median_iri_error, 100 * sum.worst_iri_error, sum.sections_without_profile, rep.seconds);
    if (!out.empty()) write_evaluation_csv(out, sum);
  } catch (const std::exception& e) {
    std::cerr << "campaign_study: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
