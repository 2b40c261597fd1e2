#include "roadfleet/pipeline/wheelbase_estimate.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "roadfleet/inverse/chainage_mapping.h"
#include "roadfleet/inverse/invert_half_car.h"
#include "roadfleet/passfile/pass_kinematics.h"
#include "roadfleet/pipeline/alignment.h"
#include "roadfleet/signal/band_pass.h"
#include "roadfleet/signal/statistics.h"

namespace roadfleet {

namespace {

// Slope of a profile on a uniform grid, (y[j+1] - y[j]) / h; NaN where either is.
std::vector<double> slope(const std::vector<double>& y, double h) {
  std::vector<double> s(y.size() > 1 ? y.size() - 1 : 0);
  for (std::size_t j = 0; j + 1 < y.size(); ++j) s[j] = (y[j + 1] - y[j]) / h;
  return s;
}

// band_pass_wavelength over the finite run of a NaN-padded grid signal.
std::vector<double> band_passed(const std::vector<double>& x, double h, double min_wl, double max_wl) {
  std::size_t a = 0, b = x.size();
  while (a < b && !std::isfinite(x[a])) ++a;
  while (b > a && !std::isfinite(x[b - 1])) --b;
  std::vector<double> out(x.size(), NAN);
  if (b - a < 8) return out;
  const auto f = band_pass_wavelength(std::span<const double>(x).subspan(a, b - a), h, min_wl, max_wl);
  std::copy(f.begin(), f.end(), out.begin() + static_cast<std::ptrdiff_t>(a));
  return out;
}

// rear - beta front, beta = <front, rear> / <front, front> over the finite samples.
std::vector<double> remove_lag0_projection(const std::vector<double>& front, const std::vector<double>& rear) {
  double sab = 0, saa = 0;
  for (std::size_t j = 0; j < rear.size(); ++j)
    if (std::isfinite(front[j]) && std::isfinite(rear[j])) {
      sab += front[j] * rear[j];
      saa += front[j] * front[j];
    }
  const double beta = saa > 0 ? sab / saa : 0.0;
  std::vector<double> out(rear.size());
  for (std::size_t j = 0; j < rear.size(); ++j) out[j] = rear[j] - beta * (std::isfinite(front[j]) ? front[j] : 0.0);
  return out;
}

}  // namespace

HalfCarParameters nominal_half_car_at(const HalfCarParameters& nominal, double wheelbase_m) {
  const double L0 = nominal.wheelbase_m(), f = nominal.D1_m / L0;
  HalfCarParameters p = nominal;
  p.D1_m = f * wheelbase_m;
  p.D2_m = (1 - f) * wheelbase_m;
  p.Is_kgm2 *= (wheelbase_m / L0) * (wheelbase_m / L0);
  return p;
}

WheelbaseEstimate estimate_wheelbase(std::span<const double> accel, std::span<const double> pitch_rate, double dt,
                                     std::span<const double> distance, const HalfCarParameters& nominal,
                                     const WheelbaseEstimateOptions& o) {
  WheelbaseEstimate e;
  const std::size_t n = accel.size();
  if (pitch_rate.size() != n || distance.size() != n) {
    e.reason = "signal sizes differ";
    return e;
  }
  if (n < 16 || !(dt > 0)) {
    e.reason = "too few samples";
    return e;
  }
  if (!(o.min_wheelbase_m > 0) || !(o.max_wheelbase_m > o.min_wheelbase_m) || !(o.grid_spacing_m > 0)) {
    e.reason = "invalid options";
    return e;
  }
  // Samples with strictly increasing distance (a stopped vehicle repeats it).
  std::vector<std::size_t> keep{0};
  double vmax = 0;
  for (std::size_t i = 1; i < n; ++i) {
    vmax = std::max(vmax, (distance[i] - distance[i - 1]) / dt);
    if (distance[i] > distance[keep.back()] + 1e-9) keep.push_back(i);
  }
  const double covered = distance[keep.back()] - distance[keep.front()];
  if (keep.size() < 16 || covered < o.min_distance_m) {
    e.reason = "pass too short (" + std::to_string(covered) + " m)";
    return e;
  }
  std::vector<double> d(keep.size());
  for (std::size_t k = 0; k < keep.size(); ++k) d[k] = distance[keep[k]];

  const double h = o.grid_spacing_m;
  const auto G = static_cast<std::size_t>(std::floor(covered / h)) + 1;
  // The rear record is compared `centre` ahead (a whole number of grid steps): the
  // correlation's lag is then L - centre, searched over +- half_range.
  const auto centre_steps = static_cast<std::size_t>(std::lround(0.5 * (o.min_wheelbase_m + o.max_wheelbase_m) / h));
  const double centre = static_cast<double>(centre_steps) * h;
  const double half_range = 0.5 * (o.max_wheelbase_m - o.min_wheelbase_m);
  std::vector<double> grid(G);
  for (std::size_t j = 0; j < G; ++j) grid[j] = d.front() + static_cast<double>(j) * h;
  InverseOptions inv;
  inv.band_limit_cutoff_hz = band_limit_cutoff_hz(1.05 * vmax, o.shortest_wavelength_m);

  double L = nominal.wheelbase_m();
  std::vector<double> front_slope, rear_slope;
  AlignmentResult peak;
  std::vector<double> r1(keep.size()), r2(keep.size());
  for (int it = 0; it < std::max(1, o.iterations); ++it) {
    const AxleProfiles ap = invert_half_car(nominal_half_car_at(nominal, L), accel, pitch_rate, dt, inv);
    for (std::size_t k = 0; k < keep.size(); ++k) {
      r1[k] = ap.axle1_m[keep[k]];
      r2[k] = ap.axle2_m[keep[k]];
    }
    front_slope = band_passed(slope(resample_on_chainage(d, r1, grid), h), h, o.min_wavelength_m, o.max_wavelength_m);
    std::vector<double> rear =
        band_passed(slope(resample_on_chainage(d, r2, grid), h), h, o.min_wavelength_m, o.max_wavelength_m);
    // Parameter errors mix the axles (see the header): rear = r(x - L) + e r(x) + ...,
    // whose lag-0 peak's side lobes would pull the lag-L peak; its projection on the
    // front record at lag 0 is removed first (what remains is of second order in e).
    const std::vector<double> residual = remove_lag0_projection(front_slope, rear);
    rear_slope.assign(rear.size(), NAN);
    for (std::size_t j = 0; j + centre_steps < rear.size(); ++j) rear_slope[j] = residual[j + centre_steps];
    peak = align_profiles(front_slope, rear_slope, h, half_range, o.min_wavelength_m, o.max_wavelength_m);
    if (!peak.valid) break;
    const double next = centre + peak.offset_m;
    const bool converged = std::abs(next - L) < 0.1 * h;
    L = next;
    if (converged) break;
  }
  e.correlation = peak.correlation;
  if (!peak.valid) {
    e.reason = "no correlation peak inside " + std::to_string(o.min_wheelbase_m) + "-" +
               std::to_string(o.max_wheelbase_m) + " m";
    return e;
  }
  e.wheelbase_m = L;

  // Spread over half-overlapping windows along the pass.
  const auto W = static_cast<std::size_t>(o.window_m / h);
  std::vector<double> per_window;
  if (W >= 16 && front_slope.size() >= W)
    for (std::size_t j0 = 0; j0 + W <= front_slope.size(); j0 += W / 2) {
      const AlignmentResult w =
          align_profiles(std::span<const double>(front_slope).subspan(j0, W),
                         std::span<const double>(rear_slope).subspan(j0, W), h, half_range, o.min_wavelength_m,
                         std::min(o.max_wavelength_m, o.window_m / 4));
      if (w.valid) per_window.push_back(centre + w.offset_m);
    }
  e.windows = per_window.size();
  if (per_window.size() >= 3) e.window_spread_m = robust_sigma(per_window);
  if (e.correlation < o.min_correlation) {
    e.reason = "peak correlation " + std::to_string(e.correlation) + " below " + std::to_string(o.min_correlation);
    return e;
  }
  e.valid = true;
  return e;
}

WheelbaseEstimate estimate_pass_wheelbase(const Pass& pass, const HalfCarParameters& nominal,
                                          const WheelbaseEstimateOptions& options) {
  if (pass.model != VehicleModel::half_car) {
    WheelbaseEstimate e;
    e.reason = "not a half-car pass";
    return e;
  }
  if (pass.fixes.empty()) {
    WheelbaseEstimate e;
    e.reason = "no GPS fix (no speed)";
    return e;
  }
  const std::vector<double> d = distance_from_speed(pass);
  return estimate_wheelbase(pass.accel_z_mps2, pass.pitch_rate_radps, nominal_sample_interval_s(pass), d, nominal,
                            options);
}

std::vector<VehicleWheelbaseEstimate> estimate_vehicle_wheelbases(std::span<const Pass> passes,
                                                                  const HalfCarParameters& nominal,
                                                                  const WheelbaseEstimateOptions& options) {
  std::vector<VehicleWheelbaseEstimate> out;
  std::map<std::string, std::size_t> index;
  std::vector<std::vector<double>> values, correlations;
  for (const Pass& p : passes) {
    if (p.model != VehicleModel::half_car) continue;
    auto [it, fresh] = index.try_emplace(p.vehicle_id, out.size());
    if (fresh) {
      out.push_back({});
      out.back().vehicle_id = p.vehicle_id;
      values.emplace_back();
      correlations.emplace_back();
    }
    const std::size_t v = it->second;
    ++out[v].passes_tried;
    const WheelbaseEstimate e = estimate_pass_wheelbase(p, nominal, options);
    if (!e.valid) continue;
    values[v].push_back(e.wheelbase_m);
    correlations[v].push_back(e.correlation);
  }
  for (std::size_t v = 0; v < out.size(); ++v) {
    out[v].passes_used = values[v].size();
    if (values[v].empty()) continue;
    out[v].wheelbase_m = median(values[v]);
    out[v].pass_spread_m = values[v].size() == 1 ? 0.0 : robust_sigma(values[v]);
    out[v].median_correlation = median(correlations[v]);
  }
  return out;
}

}  // namespace roadfleet
