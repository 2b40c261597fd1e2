// fleetctl invert: direct-integration inverse of one pass with known vehicle parameters.
#include <array>
#include <cmath>
#include <optional>
#include <span>
#include <cstdio>
#include <fstream>

#include <spdlog/spdlog.h>

#include "commands.h"
#include "roadfleet/inverse/band_limit.h"
#include "roadfleet/inverse/invert_half_car.h"
#include "roadfleet/inverse/invert_sprung_mass.h"
#include "roadfleet/inverse/noise_floor.h"
#include "roadfleet/passfile/pass_csv.h"
#include "roadfleet/passfile/pass_kinematics.h"
#include "roadfleet/signal/statistics.h"
#include "roadfleet/vehicle/vehicle_yaml.h"

namespace fleetctl {
namespace {

struct InvertArgs {
  std::string pass_file, vehicle_file, out_file;
  std::string shortest_wavelength = "auto";
};

/// --shortest-wavelength: "auto" (nullopt) or metres >= 0.
std::optional<double> parse_shortest_wavelength(const std::string& text) {
  if (text == "auto") return std::nullopt;
  std::size_t used = 0;
  double w = -1;
  try {
    w = std::stod(text, &used);
  } catch (const std::exception&) {
  }
  if (used != text.size() || !(w >= 0))
    throw InputError("--shortest-wavelength: expected 'auto' or a wavelength in metres >= 0, got '" + text + "'");
  return w;
}

const roadfleet::Vehicle& pick_vehicle(const std::vector<roadfleet::Vehicle>& fleet, const roadfleet::Pass& pass,
                                       const std::string& file) {
  for (const auto& v : fleet)
    if (v.vehicle_id == pass.vehicle_id) return v;
  if (fleet.size() == 1) {
    spdlog::warn("{}: vehicle_id {} differs from the pass's {}; using it anyway", file, fleet[0].vehicle_id,
                 pass.vehicle_id);
    return fleet[0];
  }
  throw InputError(file + ": no vehicle with vehicle_id " + pass.vehicle_id);
}

void write_value(std::FILE* f, double v) {
  if (std::isfinite(v)) std::fprintf(f, "%.9e", v);
}

void run_invert(const InvertArgs& args) {
  using namespace roadfleet;
  const Pass pass = read_pass_csv(args.pass_file);
  std::vector<Vehicle> fleet;
  try {
    fleet = load_vehicles(args.vehicle_file);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  const Vehicle& vehicle = pick_vehicle(fleet, pass, args.vehicle_file);
  if (vehicle.model() != pass.model)
    throw InputError(args.vehicle_file + ": vehicle " + vehicle.vehicle_id + " is " + std::string(to_string(vehicle.model())) +
                     " but the pass is " + std::string(to_string(pass.model)));
  const std::vector<double> speed = speed_at_samples(pass);
  const std::vector<double> distance = distance_from_speed(pass);
  const double dt = pass.sample_interval_s();
  std::optional<double> shortest_m = parse_shortest_wavelength(args.shortest_wavelength);
  if (!shortest_m) {  // from the pass's own noise floor (inverse/noise_floor.h)
    std::vector<double> moving;
    for (double v : speed)
      if (v > 0.5) moving.push_back(v);
    if (moving.empty()) throw InputError(args.pass_file + ": the vehicle does not move (speed <= 0.5 m/s throughout)");
    const std::array<std::span<const double>, 2> signals{pass.accel_z_mps2, pass.pitch_rate_radps};
    const CleanBand clean = clean_shortest_wavelength(signals, dt, median(moving));
    shortest_m = clean.shortest_wavelength_m;
    if (clean.measured)
      spdlog::info("{}: shortest wavelength kept {} m (band SNR {:.1f} there, from the pass's noise floor)",
                   args.pass_file, clean.shortest_wavelength_m, clean.band_snr);
    else
      spdlog::warn("{}: no band clean down to {} m (noisy sensor, or too short to judge); {} m kept", args.pass_file,
                   kShortestWavelengthCandidates_m.back(), clean.shortest_wavelength_m);
  }
  InverseOptions options;
  if (*shortest_m > 0)
    options.band_limit_cutoff_hz = band_limit_cutoff_hz(*std::max_element(speed.begin(), speed.end()), *shortest_m);
  AxleProfiles profiles;
  if (const auto* hc = std::get_if<HalfCarParameters>(&vehicle.parameters)) {
    profiles = invert_half_car(*hc, pass.accel_z_mps2, pass.pitch_rate_radps, dt, options);
  } else {
    profiles.axle1_m = invert_sprung_mass(std::get<SprungMassParameters>(vehicle.parameters), pass.accel_z_mps2, dt, options);
  }
  std::FILE* f = std::fopen(args.out_file.c_str(), "w");
  if (!f) throw std::runtime_error(args.out_file + ": cannot open for writing");
  std::fprintf(f, "t_s,distance_m,axle1_elevation_m,axle2_elevation_m\n");
  for (std::size_t i = 0; i < pass.size(); ++i) {
    std::fprintf(f, "%.6f,%.4f,", pass.t_s[i], distance[i]);
    write_value(f, profiles.axle1_m[i]);
    std::fputc(',', f);
    if (!profiles.axle2_m.empty()) write_value(f, profiles.axle2_m[i]);
    std::fputc('\n', f);
  }
  std::fclose(f);
  spdlog::info("{}: {} samples inverted with {} ({}), band limit {:.1f} Hz, first {} samples settling (empty)",
               args.out_file, pass.size(), vehicle.vehicle_id, to_string(vehicle.model()), options.band_limit_cutoff_hz,
               settling_samples(options, dt));
}

}  // namespace

void add_invert_command(CLI::App& app) {
  auto args = std::make_shared<InvertArgs>();
  CLI::App* cmd = app.add_subcommand("invert", "Road profile under each axle of one pass, vehicle parameters known");
  cmd->add_option("--pass", args->pass_file, "fleet-pass/1 CSV file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--vehicle", args->vehicle_file, "vehicle parameter YAML (one vehicle or a vehicles: list)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out_file,
                  "output CSV: t_s,distance_m,axle1_elevation_m,axle2_elevation_m; distance_m is the front\n"
                  "axle's from 0 at the first sample (speed integrated), axle 2 is the road one wheelbase\n"
                  "behind (empty for a sprung mass); empty while the inverse settles")
      ->required();
  cmd->add_option("--shortest-wavelength", args->shortest_wavelength,
                  "band limit of the measured signals in metres of road (0: none); auto: the shortest\n"
                  "wavelength whose band stands above the pass's own noise floor (0.3-2 m)")
      ->capture_default_str();
  cmd->callback([args] { run_invert(*args); });
}

}  // namespace fleetctl
