#pragma once
// A simulated drive-by campaign, so the system can be tried without vehicles: a curved
// road, its true profile, a fleet of vehicles whose parameters the solver is not told,
// and their passes as a real recorder would write them (already moving when recording
// starts, varying speed, GPS fixes with metres of error, noisy IMU).
//
// The vehicle responses come from the exact state-space model (exact_forward.h) at a
// quarter of the sample interval, never from the Newmark code the inverse uses.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "roadfleet/geo/road_network.h"
#include "roadfleet/passfile/pass.h"
#include "roadfleet/road/iso8608.h"
#include "roadfleet/road/road_profile.h"
#include "roadfleet/vehicle/vehicle.h"

namespace roadfleet {

struct ScenarioConfig {
  // Road
  std::string road_id = "R1";
  double road_length_m = 1000.0;
  double turn_deg = 60.0;
  GeoPoint origin{53.30, -6.22};
  double heading_deg = 45.0;
  double section_length_m = 100.0;
  Iso8608Class road_class = Iso8608Class::B;
  // Fleet
  VehicleModel model = VehicleModel::half_car;
  std::size_t vehicles = 6;
  std::size_t passes_per_vehicle = 2;
  /// Further passes per vehicle in the other direction (towards lower chainage), over the
  /// other lane: its own profile, same class. GPS on the road centreline either way.
  std::size_t reverse_passes_per_vehicle = 0;
  /// Relative spread (uniform +-) of every parameter around the reference vehicle
  /// (half-car: all but the lever arms D1, D2).
  double parameter_spread = 0.10;
  /// Half-car wheelbase D1 + D2 of every vehicle; 0: Table 1's 4.75 m. D1 / L stays
  /// Table 1's 0.5 and Is scales with L^2, so the dynamic index Is / (ms D1 D2) stays
  /// Table 1's 1.02 (a longer body has a larger pitch inertia).
  double wheelbase_m = 0.0;
  // Driving and recording
  double speed_min_mps = 12.0, speed_max_mps = 25.0;
  double sample_rate_hz = 1000.0;
  double gps_rate_hz = 1.0;
  double gps_error_m = 3.0;        ///< std of each horizontal coordinate
  double gps_speed_error_mps = 0.1;
  double snr_power_ratio = 100.0;  ///< Eq. 34-35; infinity for noise-free
  /// Recording starts at a random chainage in [0, this] (vehicle already moving).
  double max_start_offset_m = 150.0;
  std::string start_utc_date = "2026-12-01";
  std::uint64_t seed = 2026;
  /// 0: the drives (speeds, recording starts, noise, GPS) follow from `seed`; otherwise from
  /// this, with the same road and vehicles: a later campaign of the same fleet on the same
  /// road (with a later start_utc_date, and deterioration below).
  std::uint64_t drive_seed = 0;
  // Deterioration: the same road later, rougher on some sections (both lanes).
  /// Section indices (of section_length_m from chainage 0) that deteriorated.
  std::vector<std::size_t> deteriorated_sections;
  /// The road's elevation is scaled by this on the deteriorated sections (IRI grows by about
  /// the factor), with 5 m cosine ramps inside each stretch so no step is made.
  double deterioration_factor = 1.0;
  /// Added distress: this many potholes per deteriorated section, raised-cosine dips
  /// 0.6-1.2 m long, pothole_depth_m x U(0.5, 1) deep, at random places (from `seed`).
  std::size_t potholes_per_section = 0;
  double pothole_depth_m = 0.015;
};

/// Loads a scenario YAML (keys as the fields above); unknown keys are an error naming
/// the file and key. deteriorated_sections is a list of indices below the road's section
/// count; deterioration_factor > 0, pothole_depth_m >= 0.
ScenarioConfig load_scenario_config(const std::filesystem::path& path);

struct Scenario {
  ScenarioConfig config;
  GeneratedNetwork network;
  RoadProfile true_profile;  ///< forward lane, tyre-patch filtered, chainage of the road
  RoadProfile true_profile_reverse;  ///< reverse lane (empty without reverse passes), road chainage
  std::vector<Vehicle> vehicles;
  std::vector<Pass> passes;
  /// Per pass, the true front-axle chainage (m, road chainage) at every recorded sample:
  /// what map matching should recover.
  std::vector<std::vector<double>> true_chainage_m;
};

Scenario simulate_scenario(const ScenarioConfig& config);

/// The deterioration of `config` applied to a raw (unfiltered) profile on road chainage:
/// scaled elevation on the deteriorated sections, then the potholes (seeded by
/// config.seed + salt). Unchanged without deteriorated sections.
RoadProfile deteriorate_profile(const RoadProfile& raw, const ScenarioConfig& config, std::uint64_t salt = 0);

/// The true profile of the lane driven in `direction`.
const RoadProfile& true_profile(const Scenario& scenario, TravelDirection direction);

/// Writes DIR/roads.geojson, DIR/passes/<pass>.csv, DIR/truth/vehicles.yaml and
/// DIR/truth/profile_<road>_fwd.csv (chainage_m,elevation_m), and _rev.csv with reverse passes.
void write_scenario(const std::filesystem::path& dir, const Scenario& scenario);

/// File name of a pass inside DIR/passes.
std::string pass_file_name(const Pass& pass);

}  // namespace roadfleet
