// fleetctl solve: the section pipeline offline (libs/pipeline), outputs of docs/formats.md.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "commands.h"
#include "roadfleet/geo/road_network.h"
#include "roadfleet/passfile/pass_csv.h"
#include "roadfleet/pipeline/known_vehicles.h"
#include "roadfleet/pipeline/pipeline_config.h"
#include "roadfleet/pipeline/section_solver.h"
#include "roadfleet/pipeline/solve_outputs.h"

namespace fleetctl {
namespace {

struct SolveArgs {
  std::string roads, passes, out, config, vehicles;
  bool no_progress = false;
};

// "[#####.....] 3/8 R1/fwd/2  ETA 12 s" on stderr, redrawn in place.
class ProgressBar {
 public:
  void update(std::size_t done, std::size_t total, const std::string& id) {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    const double eta = done ? el / static_cast<double>(done) * static_cast<double>(total - done) : 0.0;
    const int width = 30, fill = total ? static_cast<int>(width * done / total) : width;
    std::fprintf(stderr, "\r[%s%s] %zu/%zu sections  %-16s ETA %4.0f s ", std::string(fill, '#').c_str(),
                 std::string(width - fill, '.').c_str(), done, total, id.c_str(), eta);
    if (done == total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

void run_solve(const SolveArgs& a) {
  using namespace roadfleet;
  PipelineConfig config;
  RoadNetwork net;
  CalibrationBook book;
  try {
    if (!a.config.empty()) config = load_pipeline_config(a.config);
    net = load_road_network(a.roads);
    book = make_calibration_book(config);
    if (!a.vehicles.empty()) load_known_vehicles(a.vehicles, book, config);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  std::vector<PassFileError> errors;
  const std::vector<Pass> passes = read_pass_directory(a.passes, &errors);
  for (const auto& e : errors) std::cerr << "fleetctl: skipped " << e.message << "\n";
  spdlog::info("{} road(s), {} pass(es) read, {} file(s) skipped", net.roads().size(), passes.size(), errors.size());
  ProgressBar bar;
  SolveProgress progress;
  if (!a.no_progress) progress = [&](std::size_t d, std::size_t t, const std::string& id) { bar.update(d, t, id); };
  const SolveReport rep = solve_offline(net, passes, config, book, progress);
  // Passes start and end mid-section as a matter of course: those notes are detail.
  std::size_t partial = 0;
  for (const auto& w : rep.warnings) {
    if (w.find("only partly covered") != std::string::npos) {
      ++partial;
      spdlog::debug("{}", w);
    } else {
      spdlog::warn("{}", w);
    }
  }
  if (partial) spdlog::info("{} pass/section pairs only partly covered were skipped (--log-level debug lists them)", partial);
  write_solve_outputs(a.out, net, rep, book);

  std::printf("%-16s %-22s %6s %4s %9s %5s %10s %7s\n", "section", "status", "passes", "veh", "IRI m/km", "class",
              "spread mm", "time s");
  std::size_t with_profile = 0;
  for (const auto& r : rep.sections) {
    double spread = 0;
    std::size_t n = 0;
    for (double s : r.spread_m)
      if (std::isfinite(s)) {
        spread += s;
        ++n;
      }
    with_profile += r.has_profile();
    std::printf("%-16s %-22s %6zu %4zu %9s %5s %10s %7.2f\n", r.section.section_id.c_str(), to_string(r.status),
                r.n_passes, r.n_vehicles, r.has_profile() ? std::to_string(r.iri_m_per_km).substr(0, 6).c_str() : "-",
                r.has_profile() ? to_string(r.iso_class).c_str() : "-",
                n ? std::to_string(1000 * spread / static_cast<double>(n)).substr(0, 6).c_str() : "-", r.solve_seconds);
  }
  std::printf("%zu section(s) with data, %zu solved; %zu/%zu passes matched, %zu segments; %.1f s; outputs in %s\n",
              rep.sections.size(), with_profile, rep.passes_matched, rep.passes, rep.segments, rep.seconds,
              a.out.c_str());
}

}  // namespace

void add_solve_command(CLI::App& app) {
  auto a = std::make_shared<SolveArgs>();
  CLI::App* cmd = app.add_subcommand("solve", "Offline pipeline: passes -> per-section profiles, IRI, calibrations");
  cmd->add_option("--roads", a->roads, "road network GeoJSON")->required()->check(CLI::ExistingFile);
  cmd->add_option("--passes", a->passes, "directory of fleet-pass/1 CSV files")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--out", a->out, "output directory")->required();
  cmd->add_option("--config", a->config, "pipeline YAML (config/pipeline.yaml)")->check(CLI::ExistingFile);
  cmd->add_option("--vehicles", a->vehicles, "known vehicle parameters YAML (fixed calibrations)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--no-progress", a->no_progress, "no progress bar on stderr");
  cmd->callback([a] { run_solve(*a); });
}

}  // namespace fleetctl
