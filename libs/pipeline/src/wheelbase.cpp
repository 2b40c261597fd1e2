#include "roadfleet/pipeline/wheelbase.h"

#include <cmath>
#include <cstdio>
#include <set>

namespace roadfleet {

namespace {

const double* find(const std::map<std::string, double>& m, const std::string& id) {
  const auto it = m.find(id);
  return it == m.end() ? nullptr : &it->second;
}

std::string metres(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f m", x);
  return b;
}

// The disagreement warning, or empty.
std::string check(const std::string& vehicle_id, double given_m, WheelbaseSource source, double estimate_m,
                  const std::string& estimate_what, double tolerance) {
  if (!std::isfinite(estimate_m) || std::abs(given_m - estimate_m) <= tolerance * estimate_m) return {};
  char pct[32];
  std::snprintf(pct, sizeof pct, "%+.1f %%", 100 * (given_m - estimate_m) / estimate_m);
  return "vehicle " + vehicle_id + ": wheelbase " + metres(given_m) + " (" + std::string(to_string(source)) +
         ") differs from the " + estimate_what + " " + metres(estimate_m) + " by " + pct + "; " + metres(given_m) +
         " used";
}

}  // namespace

bool is_given(WheelbaseSource s) {
  return s == WheelbaseSource::known_vehicle || s == WheelbaseSource::vehicle_config ||
         s == WheelbaseSource::pass_header;
}

std::string_view to_string(WheelbaseSource s) {
  switch (s) {
    case WheelbaseSource::known_vehicle: return "known vehicle";
    case WheelbaseSource::vehicle_config: return "pipeline config";
    case WheelbaseSource::pass_header: return "pass header";
    case WheelbaseSource::vehicle_estimate: return "estimate over the vehicle's passes";
    case WheelbaseSource::pass_estimate: return "estimate from the pass";
    case WheelbaseSource::default_value: return "default";
  }
  return "?";
}

WheelbaseChoice resolve_wheelbase(const PipelineConfig& config, const Pass& pass, const WheelbaseEstimate* estimate) {
  const std::string& id = pass.vehicle_id;
  if (const double* w = find(config.known_wheelbase_m, id)) return {*w, WheelbaseSource::known_vehicle, {}};
  if (const double* w = find(config.wheelbase_m, id)) return {*w, WheelbaseSource::vehicle_config, {}};
  if (pass.wheelbase_m) return {*pass.wheelbase_m, WheelbaseSource::pass_header, {}};
  if (config.wheelbase_estimate.enabled) {
    if (const double* w = find(config.estimated_wheelbase_m, id)) return {*w, WheelbaseSource::vehicle_estimate, {}};
    if (estimate && estimate->valid) return {estimate->wheelbase_m, WheelbaseSource::pass_estimate, {}};
  }
  return {config.default_wheelbase_m, WheelbaseSource::default_value, {}};
}

WheelbaseChoice choose_pass_wheelbase(const PipelineConfig& config, const Pass& pass) {
  const auto& o = config.wheelbase_estimate;
  const double* vehicle_estimate = find(config.estimated_wheelbase_m, pass.vehicle_id);
  std::optional<WheelbaseEstimate> estimate;
  if (o.enabled && !vehicle_estimate && pass.model == VehicleModel::half_car) {
    // Only the whole-pass estimate is used here; the spread over windows (window_m = 0:
    // none) costs as much again and changes neither it nor its validity.
    WheelbaseEstimateOptions whole_pass = o;
    whole_pass.window_m = 0.0;
    estimate = estimate_pass_wheelbase(pass, config.consensus.half_car_initial, whole_pass);
  }
  WheelbaseChoice c = resolve_wheelbase(config, pass, estimate ? &*estimate : nullptr);
  // Vehicle estimates were checked per vehicle by with_vehicle_wheelbase_estimates.
  if (is_given(c.source) && estimate && estimate->valid)
    c.warning = check(pass.vehicle_id, c.wheelbase_m, c.source, estimate->wheelbase_m, "estimate from the pass",
                      o.disagreement);
  return c;
}

PipelineConfig with_vehicle_wheelbase_estimates(const PipelineConfig& config, std::span<const Pass> passes,
                                                std::vector<std::string>* warnings) {
  PipelineConfig out = config;
  const auto& o = config.wheelbase_estimate;
  if (!o.enabled) return out;
  for (const VehicleWheelbaseEstimate& v : estimate_vehicle_wheelbases(passes, config.consensus.half_car_initial, o)) {
    // The given wheelbases of the vehicle, each distinct value once: the configuration's,
    // else every pass header's.
    std::vector<WheelbaseChoice> given;
    std::set<double> seen;
    for (const Pass& p : passes) {
      if (p.vehicle_id != v.vehicle_id || p.model != VehicleModel::half_car) continue;
      const WheelbaseChoice c = resolve_wheelbase(config, p);
      if (is_given(c.source) && seen.insert(c.wheelbase_m).second) given.push_back(c);
    }
    if (!v.valid()) {
      if (warnings && given.empty())
        warnings->push_back("vehicle " + v.vehicle_id + ": no wheelbase estimate from its " +
                            std::to_string(v.passes_tried) + " pass(es); default " +
                            metres(config.default_wheelbase_m) + " used");
      continue;
    }
    out.estimated_wheelbase_m[v.vehicle_id] = v.wheelbase_m;
    if (!warnings) continue;
    const std::string what = "estimate over its " + std::to_string(v.passes_used) + " pass(es)";
    for (const WheelbaseChoice& c : given)
      if (auto w = check(v.vehicle_id, c.wheelbase_m, c.source, v.wheelbase_m, what, o.disagreement); !w.empty())
        warnings->push_back(std::move(w));
  }
  return out;
}

}  // namespace roadfleet
