#include "roadfleet/consensus/fleet_data.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "roadfleet/inverse/band_limit.h"
#include "roadfleet/inverse/chainage_mapping.h"
#include "roadfleet/signal/resample.h"

namespace roadfleet {
namespace {

std::string where(std::size_t i, const FleetPassInput& p) {
  return "prepare_fleet_data: pass " + std::to_string(i) + " (vehicle '" + p.vehicle_id + "')";
}

// Events mapping every grid point to its two neighbouring samples, sorted by sample index.
std::vector<GridSampleEvent> grid_events(std::span<const double> chainage, int direction, double start, double spacing,
                                         std::size_t count) {
  std::vector<GridSampleEvent> ev;
  ev.reserve(count);
  const std::size_t n = chainage.size();
  // Walk samples in time order; grid points are met in increasing (direction +1) or
  // decreasing (-1) grid index.
  std::size_t i = 1;
  for (std::size_t step = 0; step < count; ++step) {
    const std::size_t j = direction > 0 ? step : count - 1 - step;
    const double x = start + static_cast<double>(j) * spacing;
    while (i + 1 < n && (direction > 0 ? chainage[i] < x : chainage[i] > x)) ++i;
    const double c0 = chainage[i - 1], c1 = chainage[i];
    const double w = c1 != c0 ? std::clamp((x - c0) / (c1 - c0), 0.0, 1.0) : 1.0;
    ev.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j), w});
  }
  return ev;
}

std::vector<double> apply_events(std::span<const GridSampleEvent> ev, std::span<const double> s, std::size_t count) {
  std::vector<double> out(count);
  for (const auto& e : ev) out[e.grid] = (1.0 - e.weight) * s[e.hi - 1] + e.weight * s[e.hi];
  return out;
}

}  // namespace

std::vector<double> FleetData::grid_m() const { return uniform_grid(grid_start_m, spacing_m, grid_size); }

namespace {

// prepare_fleet_data, with the body kinematics of pass i taken from known_bodies->passes[i]
// when given.
FleetData prepare(std::span<const FleetPassInput> passes, const FleetDataOptions& options,
                  const FleetData* known_bodies) {
  if (known_bodies && known_bodies->passes.size() != passes.size())
    throw std::invalid_argument("realigned_fleet_data: " + std::to_string(passes.size()) + " passes, " +
                                std::to_string(known_bodies->passes.size()) + " before");
  if (passes.empty()) throw std::invalid_argument("prepare_fleet_data: no passes");
  if (!(options.grid_spacing_m > 0)) throw std::invalid_argument("prepare_fleet_data: grid_spacing_m must be > 0");
  FleetData fd;
  fd.model = passes.front().model;
  fd.newmark = options.inverse.newmark;
  fd.spacing_m = options.grid_spacing_m;
  double lo = -INFINITY, hi = INFINITY;
  for (std::size_t i = 0; i < passes.size(); ++i) {
    const FleetPassInput& in = passes[i];
    const bool hc = in.model == VehicleModel::half_car;
    if (in.model != fd.model) throw std::invalid_argument(where(i, in) + ": model differs from the first pass's");
    if (!(in.dt_s > 0)) throw std::invalid_argument(where(i, in) + ": dt_s must be > 0");
    const std::size_t n = in.accel_mps2.size();
    if (n < 3 || in.front_chainage_m.size() != n)
      throw std::invalid_argument(where(i, in) + ": front_chainage_m and accel_mps2 must have the same size >= 3");
    if (hc && in.pitch_rate_radps.size() != n)
      throw std::invalid_argument(where(i, in) + ": pitch_rate_radps must have the size of accel_mps2");
    if (hc && !(in.wheelbase_m > 0)) throw std::invalid_argument(where(i, in) + ": wheelbase_m must be > 0");
    FleetPassData p;
    auto it = std::find(fd.vehicle_ids.begin(), fd.vehicle_ids.end(), in.vehicle_id);
    p.vehicle = static_cast<std::size_t>(it - fd.vehicle_ids.begin());
    if (it == fd.vehicle_ids.end()) fd.vehicle_ids.push_back(in.vehicle_id);
    p.model = in.model;
    p.dt_s = in.dt_s;
    p.wheelbase_m = in.wheelbase_m;
    p.direction = in.front_chainage_m.back() >= in.front_chainage_m.front() ? +1 : -1;
    for (std::size_t k = 1; k < n; ++k)
      if (p.direction * (in.front_chainage_m[k] - in.front_chainage_m[k - 1]) < 0)
        throw std::invalid_argument(where(i, in) + ": front_chainage_m is not monotonic at sample " +
                                    std::to_string(k));
    const auto& opt = options.inverse;
    if (known_bodies) {
      p.body = known_bodies->passes[i].body;
    } else {
      const auto a = band_limit(in.accel_mps2, in.dt_s, opt.band_limit_cutoff_hz, opt.band_limit_order);
      const auto w = hc ? band_limit(in.pitch_rate_radps, in.dt_s, opt.band_limit_cutoff_hz, opt.band_limit_order)
                        : std::vector<double>{};
      p.body = integrate_body_kinematics(a, w, in.dt_s, opt.newmark);
      if (opt.detrend_body_motion) detrend_body_motion(p.body);
    }
    p.front_chainage_m = in.front_chainage_m;
    if (hc) p.rear_chainage_m = rear_axle_chainage(p.front_chainage_m, in.wheelbase_m, p.direction);
    const std::size_t s0 = std::min(settling_samples(opt, in.dt_s), n - 2);
    for (const auto* c : {&p.front_chainage_m, &p.rear_chainage_m}) {
      if (c->empty()) continue;
      const double a0 = (*c)[s0], a1 = c->back();
      lo = std::max(lo, std::min(a0, a1));
      hi = std::min(hi, std::max(a0, a1));
    }
    fd.passes.push_back(std::move(p));
  }
  lo += options.margin_m;
  hi -= options.margin_m;
  const double h = fd.spacing_m;
  fd.grid_start_m = std::ceil(lo / h - 1e-9) * h;
  if (!(hi > fd.grid_start_m + h))
    throw std::invalid_argument("prepare_fleet_data: the passes have no common stretch (after settling and margin)");
  fd.grid_size = static_cast<std::size_t>(std::floor((hi - fd.grid_start_m) / h + 1e-9)) + 1;
  for (auto& p : fd.passes) {
    p.front_events = grid_events(p.front_chainage_m, p.direction, fd.grid_start_m, h, fd.grid_size);
    if (!p.rear_chainage_m.empty())
      p.rear_events = grid_events(p.rear_chainage_m, p.direction, fd.grid_start_m, h, fd.grid_size);
    if (p.model == VehicleModel::sprung_mass) {
      p.x_grid_m = apply_events(p.front_events, p.body.x_m, fd.grid_size);
      p.a_grid_mps2 = apply_events(p.front_events, p.body.a_mps2, fd.grid_size);
    }
  }
  return fd;
}

}  // namespace

FleetData prepare_fleet_data(std::span<const FleetPassInput> passes, const FleetDataOptions& options) {
  return prepare(passes, options, nullptr);
}

FleetData realigned_fleet_data(const FleetData& before, std::span<const FleetPassInput> passes,
                               const FleetDataOptions& options) {
  return prepare(passes, options, &before);
}

}  // namespace roadfleet
