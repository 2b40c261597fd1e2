// Acceptance on a simulated 1 km campaign (issue 4).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "roadfleet/pipeline/evaluation.h"
#include "roadfleet/pipeline/section_solver.h"
#include "roadfleet/scenario/scenario.h"

namespace roadfleet {
namespace {

EvaluationSummary run(const ScenarioConfig& sc, const PipelineConfig& pc, SolveReport* rep_out = nullptr) {
  const Scenario s = simulate_scenario(sc);
  CalibrationBook book = make_calibration_book(pc);
  SolveReport rep = solve_offline(s.network.network, s.passes, pc, book);
  std::vector<SectionEvaluation> ev;
  for (const auto& r : rep.sections) {
    if (!r.has_profile()) {
      SectionEvaluation e;
      e.section_id = r.section.section_id;
      e.status = r.status + " " + r.message;
      ev.push_back(e);
      continue;
    }
    auto e = evaluate_profile(r.section.section_id, r.chainage_m, r.elevation_m, s.true_profile,
                              r.section.direction == TravelDirection::reverse);
    e.status = r.status;
    ev.push_back(e);
  }
  for (const auto& w : rep.warnings) std::printf("  warning: %s\n", w.c_str());
  const auto sum = summarise(std::move(ev));
  for (std::size_t k = 0; k < sum.sections.size(); ++k) {
    const auto& e = sum.sections[k];
    const auto& r = rep.sections[k];
    std::string offs;
    for (const auto& a : r.alignments) offs += " " + std::to_string(a.offset_m).substr(0, 5);
    std::printf("  %-10s %-22s passes %2zu veh %zu  band err %.3f corr %.3f  IRI %.3f / %.3f (%.1f %%)  %.1f s  offs%s\n",
                e.section_id.c_str(), e.status.c_str(), r.n_passes, r.n_vehicles, e.band_error, e.band_correlation,
                e.iri_estimate_m_per_km, e.iri_true_m_per_km, 100 * e.iri_error, r.solve_seconds, offs.c_str());
  }
  std::printf("  median/worst: band err %.3f/%.3f corr %.3f/%.3f IRI err %.1f/%.1f %% (%.1f s)\n", sum.median_band_error,
              sum.worst_band_error, sum.median_band_correlation, sum.worst_band_correlation,
              100 * sum.median_iri_error, 100 * sum.worst_iri_error, rep.seconds);
  if (rep_out) *rep_out = std::move(rep);
  return sum;
}

TEST(PipelineAcceptance, Slow_HalfCar1kmSixVehicles) {
  ScenarioConfig sc;
  PipelineConfig pc;
  const auto sum = run(sc, pc);
  EXPECT_EQ(sum.sections_without_profile, 0u);
  EXPECT_LE(sum.median_iri_error, 0.05);
  EXPECT_LE(sum.worst_iri_error, 0.10);
  EXPECT_GE(sum.worst_band_correlation, 0.9);
}

}  // namespace
}  // namespace roadfleet
