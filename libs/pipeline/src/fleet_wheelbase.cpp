#include "roadfleet/pipeline/fleet_wheelbase.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "roadfleet/inverse/band_limit.h"
#include "roadfleet/inverse/chainage_mapping.h"
#include "roadfleet/inverse/invert_half_car.h"
#include "roadfleet/pipeline/alignment.h"
#include "roadfleet/pipeline/section_alignment.h"
#include "roadfleet/signal/statistics.h"

namespace roadfleet {

namespace {

struct AxleProfilesOnGrid {
  std::vector<double> front_m, rear_m;  ///< NaN where the axle did not cover the grid point
};

// One segment inverted with the nominal vehicle at wheelbase_m (lever arms and rear-axle
// placement), both axles on the grid (settling samples left out).
AxleProfilesOnGrid profiles_on_grid(const PassSegment& s, double wheelbase_m, const std::vector<double>& grid,
                                    const PipelineConfig& config) {
  InverseOptions inv = inverse_options(config);
  inv.band_limit_cutoff_hz = band_limit_cutoff_hz(1.05 * s.max_speed_mps, config.wheelbase_estimate.shortest_wavelength_m);
  const HalfCarParameters p = nominal_half_car_at(config.consensus.half_car_initial, wheelbase_m);
  const AxleProfiles ap = invert_half_car(p, s.accel_mps2, s.pitch_rate_radps, s.dt_s, inv);
  const std::size_t settle = std::min(settling_samples(inv, s.dt_s), s.front_chainage_m.size());
  const std::span<const double> front_ch = std::span<const double>(s.front_chainage_m).subspan(settle);
  const std::vector<double> rear_ch = rear_axle_chainage(front_ch, wheelbase_m, s.forward ? +1 : -1);
  AxleProfilesOnGrid out;
  out.front_m = resample_on_chainage(front_ch, std::span<const double>(ap.axle1_m).subspan(settle), grid);
  out.rear_m = resample_on_chainage(rear_ch, std::span<const double>(ap.axle2_m).subspan(settle), grid);
  return out;
}

// (y[j+1] - y[j]) / h, NaN where either is; same length as y (last NaN).
std::vector<double> slope(const std::vector<double>& y, double h) {
  std::vector<double> s(y.size(), NAN);
  for (std::size_t j = 0; j + 1 < y.size(); ++j) s[j] = (y[j + 1] - y[j]) / h;
  return s;
}

// A wheelbase off by c moves the nominal lever arms by about c / 2, so the inverse mixes
// the axles more and the lags scatter more: the agreement asked for loosens with |c|
// (the measurement at the correction, which confirms it, is held to the tight one).
constexpr double kAgreementFractionOfCorrection = 0.25;

}  // namespace

std::vector<MeasuredWheelbase> measure_wheelbases_in_section(const Section& section,
                                                             std::span<const PassSegment> segments,
                                                             const std::map<std::string, double>& placement,
                                                             const PipelineConfig& config) {
  const WheelbaseEstimateOptions& o = config.wheelbase_estimate;
  const double h = o.grid_spacing_m;
  std::vector<const PassSegment*> segs;
  std::set<std::string> vehicles;
  for (const PassSegment& s : segments)
    if (s.section_id == section.section_id && s.model == VehicleModel::half_car && s.wheelbase_m > 0) {
      segs.push_back(&s);
      vehicles.insert(s.vehicle_id);
    }
  if (vehicles.size() < 2 ||
      std::none_of(vehicles.begin(), vehicles.end(), [&](const std::string& v) { return placement.count(v) > 0; }))
    return {};
  const double g0 = section.start_m - config.section_margin_m;
  const auto G = static_cast<std::size_t>(std::floor((section.end_m + config.section_margin_m - g0) / h)) + 1;
  std::vector<double> grid(G);
  for (std::size_t j = 0; j < G; ++j) grid[j] = g0 + static_cast<double>(j) * h;

  // Every pass inverted at its wheelbase (the measured vehicles' at their placement), the
  // front axles registered to each other (section_alignment.h).
  const std::size_t P = segs.size();
  std::vector<AxleProfilesOnGrid> axles(P);
  std::vector<std::vector<double>> fronts(P);
  std::size_t reference = 0;
  for (std::size_t p = 0; p < P; ++p) {
    const auto at = placement.find(segs[p]->vehicle_id);
    axles[p] = profiles_on_grid(*segs[p], at == placement.end() ? segs[p]->wheelbase_m : at->second, grid, config);
    fronts[p] = axles[p].front_m;
    if (segs[p]->accel_mps2.size() > segs[reference]->accel_mps2.size()) reference = p;
  }
  // One band: the fleet check was validated with it, and the coarse stage (D48) moved a
  // misplaced wheelbase's correction past its bound in FleetWheelbase tests.
  AlignmentOptions one_band = config.alignment;
  one_band.coarse_min_wavelength_m = 0;
  const SectionAlignment al = align_section(fronts, h, reference, one_band);
  std::vector<std::vector<double>> registered(P);
  for (std::size_t p = 0; p < P; ++p)
    if (al.passes[p].valid) registered[p] = slope(shifted_profile(fronts[p], h, al.passes[p].offset_m), h);

  std::vector<MeasuredWheelbase> out;
  std::map<std::string, std::vector<double>> references;  // by vehicle: the others' mean
  for (std::size_t p = 0; p < P; ++p) {
    const PassSegment& s = *segs[p];
    const auto at = placement.find(s.vehicle_id);
    if (at == placement.end()) continue;
    MeasuredWheelbase m;
    m.vehicle_id = s.vehicle_id;
    if (!al.passes[p].valid) {
      out.push_back(std::move(m));
      continue;
    }
    auto [ref, fresh] = references.try_emplace(s.vehicle_id);
    if (fresh) {
      std::vector<double>& sum = ref->second;
      sum.assign(G, 0.0);
      std::vector<int> count(G, 0);
      for (std::size_t q = 0; q < P; ++q) {
        if (segs[q]->vehicle_id == s.vehicle_id || registered[q].empty()) continue;
        for (std::size_t j = 0; j < G; ++j)
          if (std::isfinite(registered[q][j])) {
            sum[j] += registered[q][j];
            ++count[j];
          }
      }
      for (std::size_t j = 0; j < G; ++j) sum[j] = count[j] ? sum[j] / count[j] : NAN;
    }
    // c = L_true - L in [min_wheelbase - L, max_wheelbase - L]: the rear record, moved by
    // the pass's registration (its GPS error, common to both axles), is pre-shifted by the
    // centre of that range (offset = d c, header).
    const double L = at->second;
    const double d = s.forward ? 1.0 : -1.0;
    const double c0 = 0.5 * (o.min_wheelbase_m + o.max_wheelbase_m) - L;
    const double half_range = 0.5 * (o.max_wheelbase_m - o.min_wheelbase_m);
    const std::vector<double> rear = slope(shifted_profile(axles[p].rear_m, h, al.passes[p].offset_m + d * c0), h);
    const AlignmentResult a = align_profiles(ref->second, rear, h, half_range, o.min_wavelength_m, o.max_wavelength_m);
    if (a.valid && a.correlation >= o.min_correlation) {
      m.wheelbase_m = L + c0 + d * a.offset_m;
      m.correlation = a.correlation;
    }
    out.push_back(std::move(m));
  }
  return out;
}

FleetWheelbaseCorrection combine_wheelbase_measurements(const std::string& vehicle_id, double wheelbase_m,
                                                        double measured_at_m,
                                                        std::span<const MeasuredWheelbase> measurements,
                                                        const WheelbaseEstimateOptions& o) {
  FleetWheelbaseCorrection c;
  c.vehicle_id = vehicle_id;
  c.wheelbase_m = wheelbase_m;
  c.measured_at_m = measured_at_m;
  std::vector<double> wheelbases, correlations;
  for (const MeasuredWheelbase& m : measurements) {
    if (m.vehicle_id != vehicle_id) continue;
    ++c.lags_tried;
    if (!std::isfinite(m.wheelbase_m)) continue;
    wheelbases.push_back(m.wheelbase_m);
    correlations.push_back(m.correlation);
  }
  c.lags_used = wheelbases.size();
  if (wheelbases.empty()) return c;
  const double fleet = median(wheelbases);
  const double tolerance = std::max(o.fleet_agreement_m, kAgreementFractionOfCorrection * std::abs(fleet - measured_at_m));
  c.correction_m = fleet - wheelbase_m;
  c.spread_m = robust_sigma(wheelbases);
  c.median_correlation = median(correlations);
  c.lags_agreeing = static_cast<std::size_t>(
      std::count_if(wheelbases.begin(), wheelbases.end(), [&](double w) { return std::abs(w - fleet) <= tolerance; }));
  return c;
}

bool applies(const FleetWheelbaseCorrection& c, const WheelbaseEstimateOptions& o) {
  return c.valid() && std::abs(c.correction_m) > o.fleet_min_correction * c.wheelbase_m;
}

std::vector<FleetWheelbaseCorrection> fleet_wheelbase_corrections(
    const RoadNetwork& net, const std::map<std::string, std::vector<PassSegment>>& by_section,
    const PipelineConfig& config, const std::set<std::string>* only) {
  // Each vehicle at the wheelbase its segments carry, in order of first appearance.
  std::vector<std::pair<std::string, double>> vehicles;
  std::map<std::string, double> placed;
  for (const auto& [id, segs] : by_section)
    for (const PassSegment& s : segs)
      if (s.model == VehicleModel::half_car && s.wheelbase_m > 0 && (!only || only->count(s.vehicle_id)) &&
          placed.emplace(s.vehicle_id, s.wheelbase_m).second)
        vehicles.emplace_back(s.vehicle_id, s.wheelbase_m);
  const auto measure = [&](const std::map<std::string, double>& placement) {
    std::vector<MeasuredWheelbase> all;
    for (const auto& [id, segs] : by_section)
      if (const std::optional<Section> sec = net.find_section(id))
        for (auto& m : measure_wheelbases_in_section(*sec, segs, placement, config)) all.push_back(std::move(m));
    return all;
  };
  const std::vector<MeasuredWheelbase> at_placed = measure(placed);
  std::vector<FleetWheelbaseCorrection> out;
  for (const auto& [id, L] : vehicles)
    out.push_back(combine_wheelbase_measurements(id, L, L, at_placed, config.wheelbase_estimate));
  // Where the lags disagree, the vehicle's inverse at its wheelbase may be too far from its
  // road (lever arms off by metres): measured again from the nominal vehicle's wheelbase.
  const double nominal = config.consensus.half_car_initial.wheelbase_m();
  std::map<std::string, double> again;
  for (const FleetWheelbaseCorrection& c : out)
    if (!c.valid() && std::abs(c.wheelbase_m - nominal) > config.wheelbase_estimate.fleet_agreement_m)
      again[c.vehicle_id] = nominal;
  if (!again.empty()) {
    const std::vector<MeasuredWheelbase> at_nominal = measure(again);
    for (FleetWheelbaseCorrection& c : out)
      if (again.count(c.vehicle_id))
        c = combine_wheelbase_measurements(c.vehicle_id, c.wheelbase_m, nominal, at_nominal, config.wheelbase_estimate);
  }
  return out;
}

ConfirmedWheelbase confirm_correction(const FleetWheelbaseCorrection& next, double before_m,
                                      const WheelbaseEstimateOptions& o) {
  if (!next.valid() || std::abs(next.correction_m) > o.fleet_confirm_tolerance * next.wheelbase_m)
    return {false, before_m};
  return {true, applies(next, o) ? next.wheelbase_m + next.correction_m : next.wheelbase_m};
}

std::set<std::string> correct_wheelbases_by_fleet(const RoadNetwork& net,
                                                  const std::map<std::string, std::vector<PassSegment>>& by_section,
                                                  PipelineConfig& config, PendingWheelbaseCorrections& pending,
                                                  std::vector<std::string>* warnings) {
  const bool confirming = !pending.empty();
  std::set<std::string> given, out;
  for (const auto& [id, segs] : by_section)
    for (const PassSegment& s : segs)
      if (s.wheelbase_given) given.insert(s.vehicle_id);
  const auto& o = config.wheelbase_estimate;
  const auto note = [&](const char* format, auto... args) {
    if (!warnings) return;
    char line[256];
    std::snprintf(line, sizeof line, format, args...);
    warnings->push_back(line);
  };
  // Confirming, only the pending vehicles are measured (the others' passes still give the
  // reference, at their segments' wheelbases).
  std::set<std::string> measured;
  for (const auto& [v, before] : pending) measured.insert(v);
  for (const FleetWheelbaseCorrection& c :
       fleet_wheelbase_corrections(net, by_section, config, confirming ? &measured : nullptr)) {
    const char* id = c.vehicle_id.c_str();
    if (confirming) {
      const auto before = pending.find(c.vehicle_id);
      if (before == pending.end()) continue;
      const ConfirmedWheelbase k = confirm_correction(c, before->second, o);
      if (!k.confirmed)
        note("vehicle %s: the fleet's correction to %.2f m not confirmed at it (%s); back to %.2f m", id, c.wheelbase_m,
             c.valid() ? "measured again off by more than fleet_confirm_tolerance" : "lags disagree", k.wheelbase_m);
      if (k.wheelbase_m == c.wheelbase_m) continue;
      config.estimated_wheelbase_m[c.vehicle_id] = k.wheelbase_m;
      out.insert(c.vehicle_id);
      continue;
    }
    if (!c.valid()) continue;
    const double to = c.wheelbase_m + c.correction_m;
    if (given.count(c.vehicle_id)) {
      if (std::abs(c.correction_m) > o.disagreement * to)
        note("vehicle %s: given wheelbase %.2f m differs from the fleet's %.2f m (%zu of %zu lags agree); %.2f m used",
             id, c.wheelbase_m, to, c.lags_agreeing, c.lags_used, c.wheelbase_m);
      continue;
    }
    if (!applies(c, o)) continue;
    config.estimated_wheelbase_m[c.vehicle_id] = to;
    pending[c.vehicle_id] = c.wheelbase_m;
    out.insert(c.vehicle_id);
    note("vehicle %s: estimated wheelbase %.2f m corrected by the fleet to %.2f m (%zu of %zu lags agree, %zu tried; "
         "correlation %.2f)",
         id, c.wheelbase_m, to, c.lags_agreeing, c.lags_used, c.lags_tried, c.median_correlation);
  }
  return out;
}

}  // namespace roadfleet
