// fleetctl simulate: writes a scenario (roads, passes, truth) to try the system without vehicles.
#include <spdlog/spdlog.h>

#include "commands.h"
#include "roadfleet/scenario/scenario.h"

namespace fleetctl {
namespace {

struct SimulateArgs {
  std::string out_dir, config_file, model;
  std::size_t vehicles = 0, passes_per_vehicle = 0;
  double snr = 0;
  std::uint64_t seed = 0;
};

void run_simulate(const SimulateArgs& a) {
  using namespace roadfleet;
  ScenarioConfig c;
  if (!a.config_file.empty()) {
    try {
      c = load_scenario_config(a.config_file);
    } catch (const std::runtime_error& e) {
      throw InputError(e.what());
    }
  }
  if (!a.model.empty()) {
    const auto m = parse_vehicle_model(a.model);
    if (!m) throw CLI::ValidationError("--model", "expected half_car or sprung_mass");
    c.model = *m;
  }
  if (a.vehicles) c.vehicles = a.vehicles;
  if (a.passes_per_vehicle) c.passes_per_vehicle = a.passes_per_vehicle;
  if (a.snr > 0) c.snr_power_ratio = a.snr;
  if (a.seed) c.seed = a.seed;
  const Scenario s = simulate_scenario(c);
  write_scenario(a.out_dir, s);
  spdlog::info("{}: road {} ({:.0f} m, ISO 8608 class {}), {} {} vehicles, {} passes, SNR {}, GPS {:.1f} m at {:.0f} Hz",
               a.out_dir, c.road_id, s.network.network.roads().front().length_m(), to_string(c.road_class), c.vehicles,
               to_string(c.model), s.passes.size(), c.snr_power_ratio, c.gps_error_m, c.gps_rate_hz);
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto a = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand("simulate", "Write a simulated campaign: roads.geojson, passes/, truth/");
  cmd->add_option("--out", a->out_dir, "output directory")->required();
  cmd->add_option("--config", a->config_file, "scenario YAML (config/scenario/*.yaml); defaults are built in")
      ->check(CLI::ExistingFile);
  cmd->add_option("--model", a->model, "half_car or sprung_mass");
  cmd->add_option("--vehicles", a->vehicles, "fleet size");
  cmd->add_option("--passes-per-vehicle", a->passes_per_vehicle, "passes of each vehicle");
  cmd->add_option("--snr", a->snr, "sensor SNR as a power ratio (Eq. 34-35)");
  cmd->add_option("--seed", a->seed, "random seed");
  cmd->callback([a] { run_simulate(*a); });
}

}  // namespace fleetctl
