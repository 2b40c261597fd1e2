// Fast-path section solves (issue 10's goal: >= 50 sections/s): the demo campaign
// (config/scenario/demo.yaml, 18 passes, 6 half-cars) with every vehicle known from its
// true parameters, so every section is solved without a search: inverse with the known
// parameters, alignment, mean, IRI and its bootstrap interval. Segmenting (map matching,
// wheelbase check) is done once before the timing: it is the ingest's cost, not the solve's.
// Rates are per CPU second of the process (one thread; a busy machine stretches the wall time).
#include <benchmark/benchmark.h>

#include <string>

#include "roadfleet/pipeline/calibration_book.h"
#include "roadfleet/pipeline/known_vehicles.h"
#include "roadfleet/pipeline/pipeline_config.h"
#include "roadfleet/pipeline/section_solver.h"
#include "roadfleet/pipeline/wheelbase.h"
#include "roadfleet/scenario/scenario.h"

namespace roadfleet {
namespace {

struct DemoCampaign {
  Scenario scenario;
  PipelineConfig given;   ///< config/pipeline.yaml as the solver loads it
  PipelineConfig config;  ///< with the vehicles' wheelbase estimates, as solve_offline has them
  CalibrationBook book;
  std::map<std::string, std::vector<PassSegment>> by_section;
  std::vector<std::string> order;
  std::size_t passes_solved = 0;

  DemoCampaign() {
    const std::string root = ROADFLEET_SOURCE_DIR;
    scenario = simulate_scenario(load_scenario_config(root + "/config/scenario/demo.yaml"));
    given = load_pipeline_config(root + "/config/pipeline.yaml");
    book = make_calibration_book(given);
    add_known_vehicles(scenario.vehicles, book, given);
    config = with_vehicle_wheelbase_estimates(given, scenario.passes, nullptr);
    const NetworkProjector projector(scenario.network.network);
    std::vector<PassSegment> all;
    for (const Pass& p : scenario.passes)
      for (auto& s : segment_pass(projector, p, config, nullptr)) all.push_back(std::move(s));
    by_section = group_by_section(std::move(all));
    order = calibration_order(scenario.network.network, by_section);
    for (const auto& id : order) passes_solved += by_section.at(id).size();
  }
};

const DemoCampaign& demo_campaign() {
  static const DemoCampaign c;
  return c;
}

void BM_FastPathSections(benchmark::State& state) {
  const DemoCampaign& c = demo_campaign();
  std::size_t fast = 0;
  for (auto _ : state) {
    fast = 0;
    for (const auto& id : c.order) {
      const SectionResult r = solve_section(*c.scenario.network.network.find_section(id), c.by_section.at(id), c.book,
                                            c.config);
      fast += r.status == SectionStatus::fast_path || r.status == SectionStatus::inconsistent_passes;
      benchmark::DoNotOptimize(r.iri_m_per_km);
    }
  }
  if (fast != c.order.size()) state.SkipWithError("not every section took the fast path");
  const auto sections = static_cast<double>(state.iterations() * c.order.size());
  state.counters["sections_per_s"] = benchmark::Counter(sections, benchmark::Counter::kIsRate);
  state.counters["s_per_section"] =
      benchmark::Counter(sections, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["sections"] = static_cast<double>(c.order.size());
  state.counters["passes_per_section"] = static_cast<double>(c.passes_solved) / static_cast<double>(c.order.size());
}
BENCHMARK(BM_FastPathSections)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

// A pass of an unknown half-car map matched and cut into sections as the fleet-solver's
// match step does after the ack (segment_pass with no vehicle estimate: the whole-pass
// wheelbase estimate included), before its sections can be solved (issue 10's latency).
void BM_MatchPass(benchmark::State& state) {
  const DemoCampaign& c = demo_campaign();
  const NetworkProjector projector(c.scenario.network.network);
  std::size_t segments = 0;
  for (auto _ : state) {
    segments = 0;
    for (const Pass& p : c.scenario.passes) segments += segment_pass(projector, p, c.given, nullptr).size();
  }
  const auto passes = static_cast<double>(state.iterations() * c.scenario.passes.size());
  state.counters["passes_per_s"] = benchmark::Counter(passes, benchmark::Counter::kIsRate);
  state.counters["s_per_pass"] = benchmark::Counter(passes, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["segments"] = static_cast<double>(segments);
}
BENCHMARK(BM_MatchPass)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

}  // namespace
}  // namespace roadfleet
