#pragma once
// A randomised drive-by campaign for judging accuracy on data the method was not tuned
// on (docs/accuracy.md): a road (optionally a small network), its true profiles per
// lane, a fleet whose parameters the solver is not told, and their passes as a recorder
// writes them (`fleet-pass/1`: already moving when recording starts, recording starting
// and ending anywhere, speed varying, Gauss-Markov GNSS error, noisy IMU, no wheelbase).
//
// Independent of libs/scenario. Vehicle responses come only from the exact state-space
// model (simulation/exact_forward.h) at a quarter of the sample interval, from static
// equilibrium kRunUp_m before recording starts (the state at the first recorded sample is
// whatever the road made it).
//
// Geometry. Road R1 is a smooth curve (geo: smooth_curved_road_spec). With `network`,
// road R2 continues from R1's end with R1's end heading (a junction: passes drive R1 then
// R2 as one route, R1's chainage then R2's from 0), and road R3 branches off at the same
// junction and is driven by nobody (truth profiles only). Beyond the ends of the route a
// pass continues straight on the end heading (GNSS fixes there lie off the network).
//
// Profiles (ISO 8608, tyre-patch filtered, 0.02 m): one per lane of the route, forward
// lane (travel in vertex order) and reverse lane (travel towards lower chainage), each
// extended by kProfileMargin_m beyond the route's ends; each road's truth is the route
// profile on that road's chainage (R2: route chainage - length of R1).
//
// Passes. Each vehicle drives passes_per_vehicle in [min, max] passes, each in the
// reverse direction with probability reverse_probability. The recording starts at
// travelled distance U(-start_spread_m, start_fraction_max * L) and ends at
// L - U(-end_spread_m, (1 - end_fraction_min) L) (L: route length): anywhere, including
// before the route's start and after its end.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "roadfleet/campaign/fleet_family.h"
#include "roadfleet/campaign/gnss_error.h"
#include "roadfleet/campaign/speed_history.h"
#include "roadfleet/geo/road_network.h"
#include "roadfleet/passfile/pass.h"
#include "roadfleet/road/iso8608.h"
#include "roadfleet/road/road_profile.h"
#include "roadfleet/vehicle/vehicle.h"

namespace roadfleet {

inline constexpr double kCampaignRunUp_m = 60.0;
inline constexpr double kCampaignProfileMargin_m = 100.0;
inline constexpr int kCampaignSubsteps = 4;

struct GnssSpec {
  GnssErrorKind kind = GnssErrorKind::gauss_markov;
  double sigma_m = 3.0;          ///< per horizontal coordinate (east, north independent)
  double tau_s = 30.0;           ///< Gauss-Markov correlation time
  double rate_hz = 1.0;
  double speed_error_mps = 0.05; ///< white, on each fix's Doppler speed
};

/// Every axis of one campaign, fixed (draw_campaign in campaign_matrix.h picks them).
struct CampaignSpec {
  std::string campaign_id = "C0";
  std::uint64_t seed = 1;
  // Road
  Iso8608Class road_class = Iso8608Class::B;
  double road_length_m = 600.0;        ///< R1
  double turn_deg = 45.0;              ///< R1's total turn (left if positive)
  bool network = false;                ///< R2 continuing from R1, R3 undriven
  double second_road_length_m = 300.0; ///< R2
  double branch_road_length_m = 200.0; ///< R3
  double section_length_m = 100.0;
  GeoPoint origin{53.30, -6.22};
  double heading_deg = 45.0;
  // Fleet and passes
  FleetFamily family = FleetFamily::paper_table4;
  std::size_t vehicles = 6;
  std::size_t passes_min = 1, passes_max = 4;  ///< per vehicle, uniform
  double reverse_probability = 0.5;
  // Driving
  SpeedMode speed_mode = SpeedMode::varying;
  double speed_min_mps = 12.0, speed_max_mps = 25.0;
  // Recording
  double start_spread_m = 30.0, start_fraction_max = 0.35;
  double end_spread_m = 30.0, end_fraction_min = 0.65;
  double sample_rate_hz = 1000.0;
  double snr_power_ratio = 100.0;      ///< Eq. 34-35 (power ratio); infinity: noise-free
  GnssSpec gnss;
  std::string start_utc_date = "2026-12-01";
};

/// Throws std::invalid_argument naming the field unless the spec is usable.
void validate(const CampaignSpec& spec);

/// The true profile of one lane of one road, on that road's chainage.
struct LaneTruth {
  std::string road_id;
  TravelDirection direction = TravelDirection::forward;
  RoadProfile profile;
};

/// What happened in one pass, for the evaluation.
struct PassTruth {
  std::string pass_id, vehicle_id;
  TravelDirection direction = TravelDirection::forward;
  /// Route chainage of the front axle at every recorded sample (R1 chainage, then R2's
  /// plus R1's length).
  std::vector<double> route_chainage_m;
  double wheelbase_m = 0.0;  ///< 0 for a sprung mass
};

struct Campaign {
  CampaignSpec spec;
  GeneratedNetwork network;
  std::vector<std::string> driven_roads;   ///< R1 (, R2): the route, in order
  std::vector<std::string> undriven_roads; ///< R3 with network
  std::vector<LaneTruth> truths;           ///< every road, both lanes
  std::vector<Vehicle> vehicles;
  std::vector<Pass> passes;
  std::vector<PassTruth> pass_truths;      ///< parallel to passes

  /// nullptr if absent.
  const LaneTruth* truth(std::string_view road_id, TravelDirection direction) const;
};

/// Deterministic in spec (the seed included). Throws std::invalid_argument on a bad spec.
Campaign generate_campaign(const CampaignSpec& spec);

/// A section the passes should let the pipeline solve: both axles of at least
/// min_vehicles distinct vehicles recorded over it in its direction (spanning
/// [start - margin, end + margin]; at a road end, to within end_allowance_m of it).
struct ExpectedSection {
  std::string section_id;
  std::size_t vehicles = 0;  ///< distinct vehicles covering it
  std::size_t passes = 0;
};
std::vector<ExpectedSection> expected_sections(const Campaign& campaign, std::size_t min_vehicles = 3,
                                               double margin_m = 2.0, double end_allowance_m = 15.0);

/// Writes the campaign in the project's formats: DIR/roads.geojson, DIR/passes/*.csv
/// (fleet-pass/1, no wheelbase), DIR/truth/vehicles.yaml (true parameters, D1 and D2
/// included), DIR/truth/profile_<road>_<fwd|rev>.csv (chainage_m,elevation_m) for every
/// road, and DIR/truth/campaign.yaml (the spec and the expected sections).
void write_campaign(const std::filesystem::path& dir, const Campaign& campaign);

/// `<vehicle_id>_<start_utc with ':' as '-'>.csv`.
std::string campaign_pass_file_name(const Pass& pass);

std::string_view to_string(SpeedMode m);
SpeedMode parse_speed_mode(std::string_view text);
std::string_view to_string(GnssErrorKind k);
GnssErrorKind parse_gnss_error_kind(std::string_view text);

}  // namespace roadfleet
