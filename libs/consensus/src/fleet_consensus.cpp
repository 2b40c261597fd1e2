#include "roadfleet/consensus/fleet_consensus.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>
#include <stdexcept>

#include "roadfleet/consensus/noise_twin.h"
#include "roadfleet/inverse/band_limit.h"
#include "roadfleet/inverse/noise_floor.h"
#include "roadfleet/signal/statistics.h"

namespace roadfleet {
namespace {

// The objective options without the calibration's compared band (FleetObjectiveOptions):
// the profile band's profiles are compared whole.
FleetObjectiveOptions whole_profiles(FleetObjectiveOptions o) {
  o.profile_lowpass_wavelength_m = o.profile_highpass_wavelength_m = o.compared_end_trim_m = 0.0;
  o.band_edges_m.clear();
  return o;
}

}  // namespace

ConsensusResult solve_consensus_two_band(const FleetData& profile_data, const FleetData& calibration_data,
                                         const ConsensusOptions& options, const FleetData* calibration_twin,
                                         const FleetData* profile_twin) {
  const ConsensusResult calibrated = solve_consensus(calibration_data, options, calibration_twin);
  const FleetObjectiveOptions profile_objective = whole_profiles(options.objective);
  const FleetObjective objective(profile_data, profile_objective);
  ConsensusResult r = profile_data.model == VehicleModel::half_car
                          ? evaluate_consensus(objective, calibrated.half_car, calibrated.vehicle_shift_m)
                          : evaluate_consensus(objective, calibrated.m_over_k_s2);
  if (profile_twin && profile_data.model == VehicleModel::half_car)
    r.noise_corrected_objective = noise_corrected_objective(objective, FleetObjective(*profile_twin, profile_objective),
                                                            r.half_car, r.vehicle_shift_m);
  r.sprung = calibrated.sprung;
  r.generations = calibrated.generations;
  r.evaluations = calibrated.evaluations;
  r.refine_iterations = calibrated.refine_iterations;
  r.design_rank = calibrated.design_rank;
  r.stop_reason = calibrated.stop_reason;
  r.alternative_start_run = calibrated.alternative_start_run;
  r.alternative_start_kept = calibrated.alternative_start_kept;
  r.alternative_start_cost_ratio = calibrated.alternative_start_cost_ratio;
  r.wheel_restart_kept = calibrated.wheel_restart_kept;
  return r;
}

double max_speed_mps(std::span<const FleetPassInput> passes) {
  double v = 0.0;
  for (const auto& p : passes)
    for (std::size_t i = 1; i < p.front_chainage_m.size(); ++i)
      v = std::max(v, std::abs(p.front_chainage_m[i] - p.front_chainage_m[i - 1]) / p.dt_s);
  return v;
}

FleetDataOptions fleet_data_options(std::span<const FleetPassInput> passes, const FleetConsensusOptions& o,
                                    double shortest_wavelength_m) {
  const double vmax = o.max_speed_mps > 0 ? o.max_speed_mps : max_speed_mps(passes);
  if (!(vmax > 0)) throw std::invalid_argument("solve_fleet_consensus: passes do not move");
  FleetDataOptions d;
  d.inverse = o.inverse;
  d.inverse.band_limit_cutoff_hz = band_limit_cutoff_hz(kBandLimitSpeedMargin * vmax, shortest_wavelength_m);
  d.grid_spacing_m = o.grid_spacing_m;
  d.margin_m = o.margin_m;
  return d;
}

double median_band_snr(std::span<const FleetPassInput> passes, double shortest_wavelength_m) {
  std::vector<double> snr;
  for (const auto& p : passes) {
    if (p.front_chainage_m.size() < 2 || !(p.dt_s > 0)) continue;
    std::vector<double> speed(p.front_chainage_m.size() - 1);
    for (std::size_t i = 1; i < p.front_chainage_m.size(); ++i)
      speed[i - 1] = std::abs(p.front_chainage_m[i] - p.front_chainage_m[i - 1]) / p.dt_s;
    const double v = median(speed);
    try {
      snr.push_back(band_snr(p.accel_mps2, p.dt_s, v / (1.2 * shortest_wavelength_m), v / shortest_wavelength_m).snr);
    } catch (const std::invalid_argument&) {
      // too short, or the band above the noise band at this speed: no reading
    }
  }
  return snr.empty() ? std::numeric_limits<double>::quiet_NaN() : median(snr);
}

double noise_adapted_shortest_wavelength_m(std::span<const FleetPassInput> passes, double shortest_wavelength_m,
                                           double min_band_snr) {
  if (!(min_band_snr > 0)) return shortest_wavelength_m;
  std::vector<double> candidates{shortest_wavelength_m};
  for (double w : kShortestWavelengthCandidates_m)
    if (w > shortest_wavelength_m) candidates.push_back(w);
  bool measured = false;
  for (double w : candidates) {
    const double snr = median_band_snr(passes, w);
    if (std::isnan(snr)) continue;  // not readable at this wavelength: judged at the next
    measured = true;
    if (snr >= min_band_snr) return w;
  }
  return measured ? candidates.back() : shortest_wavelength_m;
}

ConsensusResult solve_fleet_consensus(std::span<const FleetPassInput> passes, const FleetConsensusOptions& o) {
  const FleetDataOptions profile_options = fleet_data_options(passes, o, o.profile_shortest_wavelength_m);
  const FleetData profile_data = prepare_fleet_data(passes, profile_options);
  const bool improved_half_car =
      profile_data.model == VehicleModel::half_car && o.consensus.mode == ConsensusMode::Improved;
  const bool refinable = improved_half_car && o.refine_min_band_snr > 0;
  const bool shift_gated = improved_half_car && o.consensus.search_vehicle_shift && o.shift_min_band_snr > 0;
  const double snr = refinable || shift_gated ? median_band_snr(passes, o.profile_shortest_wavelength_m) : 0.0;
  // The per-band objective's gate (calibration_band_edges_m), read at 1 m as D28's criterion.
  const bool banded = improved_half_car && o.calibration_band_edges_m.size() >= 2 &&
                      profile_data.vehicle_count() >= o.calibration_bands_min_vehicles &&
                      median_band_snr(passes, 1.0) >= kCleanBandMinSnr;
  ConsensusOptions consensus = o.consensus;
  if (shift_gated && !(snr >= o.shift_min_band_snr)) consensus.search_vehicle_shift = false;
  // One band for both only where nothing differs: the improved half-car's calibration
  // (noise twin, cut in space, high-pass, end trim) applies also when the profile band
  // the passes' noise chose (D28) is the calibration band's length (D41).
  if (!(o.calibration_shortest_wavelength_m > 0) ||
      (!improved_half_car && o.calibration_shortest_wavelength_m == o.profile_shortest_wavelength_m))
    return solve_consensus(profile_data, consensus);
  const bool space_band = improved_half_car && o.calibration_space_band_margin > 0;
  const FleetDataOptions calibration_options = fleet_data_options(
      passes, o, o.calibration_shortest_wavelength_m / (space_band ? o.calibration_space_band_margin : 1.0));
  if (space_band) consensus.objective.profile_lowpass_wavelength_m = o.calibration_shortest_wavelength_m;
  if (improved_half_car) {
    consensus.objective.profile_highpass_wavelength_m = o.calibration_longest_wavelength_m;
    consensus.objective.compared_end_trim_m = o.calibration_end_trim_m;
    if (banded) consensus.objective.band_edges_m = o.calibration_band_edges_m;
  }
  const FleetData calibration_data = prepare_fleet_data(passes, calibration_options);
  const bool twinned = improved_half_car && consensus.subtract_noise_spread;
  const std::vector<FleetPassInput> twin_passes = twinned ? noise_twin_passes(passes) : std::vector<FleetPassInput>{};
  std::optional<FleetData> twin;
  if (twinned) twin = prepare_fleet_data(twin_passes, calibration_options);
  const FleetData* calibration_twin = twin ? &*twin : nullptr;
  if (!refinable || !(snr >= o.refine_min_band_snr)) {
    std::optional<FleetData> profile_twin;
    if (twinned) profile_twin = prepare_fleet_data(twin_passes, profile_options);
    return solve_consensus_two_band(profile_data, calibration_data, consensus, calibration_twin,
                                    profile_twin ? &*profile_twin : nullptr);
  }
  // Clean passes: continue on the profile band from the calibration band's result.
  const ConsensusResult calibrated = solve_consensus(calibration_data, consensus, calibration_twin);
  ConsensusOptions refine = consensus;
  refine.half_car_start.assign(calibrated.half_car.begin(), calibrated.half_car.end());
  refine.half_car_start_templates.clear();
  refine.objective = whole_profiles(refine.objective);
  ConsensusResult r = solve_consensus(profile_data, refine);
  r.generations += calibrated.generations;
  r.evaluations += calibrated.evaluations;
  r.refine_iterations += calibrated.refine_iterations;
  r.wheel_restart_kept = r.wheel_restart_kept || calibrated.wheel_restart_kept;
  r.stop_reason = calibrated.stop_reason + "; band SNR " + std::to_string(static_cast<long>(snr)) +
                  ", continued on the profile band: " + r.stop_reason;
  return r;
}

}  // namespace roadfleet
