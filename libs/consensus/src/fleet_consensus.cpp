#include "roadfleet/consensus/fleet_consensus.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "roadfleet/inverse/band_limit.h"

namespace roadfleet {

ConsensusResult solve_consensus_two_band(const FleetData& profile_data, const FleetData& calibration_data,
                                         const ConsensusOptions& options) {
  const ConsensusResult calibrated = solve_consensus(calibration_data, options);
  const FleetObjective objective(profile_data, options.objective);
  ConsensusResult r = profile_data.model == VehicleModel::half_car
                          ? evaluate_consensus(objective, calibrated.half_car)
                          : evaluate_consensus(objective, calibrated.m_over_k_s2);
  r.sprung = calibrated.sprung;
  r.generations = calibrated.generations;
  r.evaluations = calibrated.evaluations;
  r.refine_iterations = calibrated.refine_iterations;
  r.design_rank = calibrated.design_rank;
  r.stop_reason = calibrated.stop_reason;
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

ConsensusResult solve_fleet_consensus(std::span<const FleetPassInput> passes, const FleetConsensusOptions& o) {
  const FleetData profile_data =
      prepare_fleet_data(passes, fleet_data_options(passes, o, o.profile_shortest_wavelength_m));
  if (!(o.calibration_shortest_wavelength_m > 0) ||
      o.calibration_shortest_wavelength_m == o.profile_shortest_wavelength_m)
    return solve_consensus(profile_data, o.consensus);
  return solve_consensus_two_band(
      profile_data, prepare_fleet_data(passes, fleet_data_options(passes, o, o.calibration_shortest_wavelength_m)),
      o.consensus);
}

}  // namespace roadfleet
