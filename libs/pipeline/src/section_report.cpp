#include "roadfleet/pipeline/section_report.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "roadfleet/inverse/drift_removal.h"
#include "roadfleet/roughness/iri.h"
#include "roadfleet/roughness/iso8608_class.h"
#include "roadfleet/signal/noise_power.h"

namespace roadfleet {

std::vector<double> pass_profile(const Eigen::MatrixXd& profiles, std::size_t pass, bool half_car) {
  std::vector<double> out(profiles.rows());
  for (Eigen::Index g = 0; g < profiles.rows(); ++g)
    out[g] = half_car ? 0.5 * (profiles(g, 2 * pass) + profiles(g, 2 * pass + 1)) : profiles(g, pass);
  return out;
}

std::vector<std::string> section_flags(const SectionResult& r, const PipelineConfig& config) {
  std::vector<std::string> out;
  if (!r.has_profile()) return out;
  if (r.n_vehicles < config.interval_min_vehicles) out.push_back(kFlagFewVehicles);
  const double width = r.iri_interval.high_m_per_km - r.iri_interval.low_m_per_km;
  if (std::isfinite(width) && width > config.max_relative_interval_width * r.iri_m_per_km)
    out.push_back(kFlagWideInterval);
  return out;
}

void report_section(const Section& section, const ConsensusResult& cr, const PipelineConfig& config,
                    SectionResult& r, const ConsensusResult* noise_twin, NoiseCorrection correction) {
  const bool hc = cr.model == VehicleModel::half_car;
  const std::size_t G = cr.grid_m.size();
  const std::size_t P = static_cast<std::size_t>(cr.profiles.cols()) / (hc ? 2 : 1);
  const double h = config.grid_spacing_m;
  if (G < 2) throw std::runtime_error("the passes have no common stretch");
  const auto fleet_profile = [&](const ConsensusResult& c) {
    std::vector<double> mean(G, 0.0);
    for (std::size_t g = 0; g < G; ++g) mean[g] = c.profiles.row(static_cast<Eigen::Index>(g)).mean();
    return remove_drift(mean, h, config.drift_cutoff_wavelength_m);
  };
  const bool twin = noise_twin && noise_twin->profiles.rows() == static_cast<Eigen::Index>(G) &&
                    noise_twin->profiles.cols() == cr.profiles.cols();
  const std::vector<double> with_noise = fleet_profile(cr);
  const std::vector<double> noise = twin ? fleet_profile(*noise_twin) : std::vector<double>{};
  std::vector<std::vector<double>> passes(P);
  for (std::size_t p = 0; p < P; ++p)
    passes[p] = remove_drift(pass_profile(cr.profiles, p, hc), h, config.drift_cutoff_wavelength_m);
  const double grid_lo = cr.grid_m.front(), grid_hi = grid_lo + h * static_cast<double>(G - 1);
  const auto not_covered = [&] {
    return std::runtime_error("the passes' common stretch does not cover the section (" + std::to_string(grid_lo) +
                              " to " + std::to_string(grid_hi) + " m)");
  };
  const double report_lo = section.at_road_start() ? std::max(section.start_m, grid_lo) : section.start_m;
  const double report_hi = section.at_road_end() ? std::min(section.end_m, grid_hi) : section.end_m;
  if (!(report_hi - report_lo >= section.length_m() - 2 * config.road_end_allowance_m - 1e-9)) throw not_covered();
  const std::size_t n = static_cast<std::size_t>(std::floor((report_hi - report_lo) / h + 1e-9)) + 1;
  r.chainage_m.resize(n);
  for (std::size_t j = 0; j < n; ++j) r.chainage_m[j] = std::min(report_lo + static_cast<double>(j) * h, report_hi);

  // IRI in the direction of travel.
  const bool forward = section.direction == TravelDirection::forward;
  // `reported`: samples at r.chainage_m.
  const auto iri_of = [&](const std::vector<double>& reported) {
    std::vector<double> dist(n), elev(n);
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t k = forward ? j : n - 1 - j;
      dist[j] = forward ? r.chainage_m[k] - report_lo : report_hi - r.chainage_m[k];
      elev[j] = reported[k];
    }
    return iri_m_per_km(dist, elev, config.iri);
  };
  const auto on_report = [&](const std::vector<double>& on_grid) {
    std::vector<double> out(n);
    for (std::size_t j = 0; j < n; ++j) out[j] = interpolate_on_grid(on_grid, grid_lo, h, r.chainage_m[j]);
    return out;
  };
  const std::vector<double> reported_with_noise = on_report(with_noise);
  for (double e : reported_with_noise)
    if (!std::isfinite(e)) throw not_covered();
  const double iri_with_noise = iri_of(reported_with_noise);
  if (twin) r.iri_noise_m_per_km = iri_of(on_report(noise));

  // The twins' profiles are a draw of the noise the passes' profiles carry (D44, D45, D47).
  PassPowerOptions pass_options;
  if (correction == NoiseCorrection::pass_power_by_noise_share)
    pass_options.weight = config.half_car_pass_power.weight(r.iri_noise_m_per_km / iri_with_noise);
  const bool by_pass_power = twin && pass_options.weight > 0 &&
                             (correction == NoiseCorrection::pass_power ||
                              correction == NoiseCorrection::pass_power_by_noise_share);
  // The passes' own noise draws: for the pass-power profile where it is reported or, as a
  // diagnosis, asked for (PipelineConfig::report_noise_iri).
  const bool pass_power = by_pass_power || (twin && config.report_noise_iri);
  std::vector<std::vector<double>> pass_noise(pass_power ? P : 0);
  for (std::size_t p = 0; p < pass_noise.size(); ++p)
    pass_noise[p] = remove_drift(pass_profile(noise_twin->profiles, p, hc), h, config.drift_cutoff_wavelength_m);
  const auto matched = [&](const PassPowerOptions& o) { return match_pass_power(with_noise, passes, pass_noise, {}, o); };
  const bool netted = twin && correction != NoiseCorrection::none && pass_options.weight > 0;
  const std::vector<double> consensus = !netted ? with_noise
                                        : correction == NoiseCorrection::fleet_noise_power
                                            ? subtract_noise_power(with_noise, noise)
                                            : matched(pass_options);

  r.elevation_m.resize(n);
  r.spread_m.resize(n);
  r.pass_profiles_m.assign(P, std::vector<double>(n));
  for (std::size_t j = 0; j < n; ++j) {
    const double x = r.chainage_m[j];
    r.elevation_m[j] = interpolate_on_grid(consensus, grid_lo, h, x);
    r.spread_m[j] = interpolate_on_grid(cr.spread_m, grid_lo, h, x);
    for (std::size_t p = 0; p < P; ++p) r.pass_profiles_m[p][j] = interpolate_on_grid(passes[p], grid_lo, h, x);
  }
  for (double e : r.elevation_m)
    if (!std::isfinite(e)) throw not_covered();

  r.iri_m_per_km = netted ? iri_of(r.elevation_m) : iri_with_noise;
  r.iri_with_noise_m_per_km = iri_with_noise;
  if (by_pass_power && pass_options.weight == 1) r.iri_pass_power_m_per_km = r.iri_m_per_km;
  else if (twin && config.report_noise_iri) r.iri_pass_power_m_per_km = iri_of(on_report(matched({})));
  try {
    Iso8608FitOptions io = config.iso8608;
    io.max_frequency_cycles_per_m = std::min(io.max_frequency_cycles_per_m, 0.5 / r.profile_shortest_wavelength_m);
    const Iso8608Estimate est = estimate_iso8608_class(r.elevation_m, h, io);
    r.gd_n0_m3 = est.gd_n0_m3;
    r.iso_class = est.iso_class;
  } catch (const std::exception& e) {
    r.message += std::string("ISO 8608 class: ") + e.what();
  }
}

}  // namespace roadfleet
