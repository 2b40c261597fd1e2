#include "roadfleet/pipeline/section_solver.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <cmath>
#include <numeric>
#include <optional>
#include <set>
#include <stdexcept>

#include "roadfleet/consensus/consensus.h"
#include "roadfleet/consensus/fleet_consensus.h"
#include "roadfleet/consensus/noise_twin.h"
#include "roadfleet/consensus/fleet_data.h"
#include "roadfleet/consensus/fleet_objective.h"
#include "roadfleet/inverse/chainage_mapping.h"
#include "roadfleet/passfile/pass_kinematics.h"
#include "roadfleet/pipeline/fleet_wheelbase.h"
#include "roadfleet/pipeline/iri_interval.h"
#include "roadfleet/pipeline/section_alignment.h"
#include "roadfleet/pipeline/section_eligibility.h"
#include "roadfleet/pipeline/section_report.h"
#include "roadfleet/pipeline/wheelbase.h"
#include "roadfleet/roughness/iri.h"

namespace roadfleet {

// ---------------------------------------------------------------------------------------
// Segmenting

std::vector<PassSegment> segment_pass(const RoadNetwork& net, const Pass& pass, const PipelineConfig& config,
                                      std::vector<std::string>* warnings) {
  const NetworkProjector projector(net);
  return segment_pass(projector, pass, config, warnings);
}

std::vector<PassSegment> segment_pass(const NetworkProjector& projector, const Pass& pass,
                                      const PipelineConfig& config, std::vector<std::string>* warnings) {
  const RoadNetwork& net = projector.network();
  const auto warn = [&](const std::string& w) {
    if (warnings) warnings->push_back(pass.pass_id() + ": " + w);
  };
  std::vector<PassSegment> out;
  const std::vector<MatchedSpan> spans =
      continue_through_junctions(net, pass, match_pass(projector, pass, config.map_matching), config.junction);
  if (spans.empty()) {
    warn("no part of the pass could be matched to a road");
    return out;
  }
  const std::vector<double> speed = speed_at_samples(pass);
  const double dt = nominal_sample_interval_s(pass);
  const bool hc = pass.model == VehicleModel::half_car;
  const WheelbaseChoice wheelbase = hc ? choose_pass_wheelbase(config, pass) : WheelbaseChoice{};
  if (!wheelbase.warning.empty()) warn(wheelbase.warning);
  const double wb = hc ? wheelbase.wheelbase_m : 0.0;
  const InverseOptions inv = inverse_options(config);
  const std::size_t settle = settling_samples(inv, dt);

  for (const MatchedSpan& span : spans) {
    const Road& road = net.roads()[span.road_index];
    const int dir = span.forward ? +1 : -1;
    const auto& ch = span.chainage_m;  // per sample of the span
    const std::size_t n = ch.size();
    if (n < 2) continue;
    for (const Section& sec : net.sections(road, span.direction())) {
      // Samples whose front axle is within the section plus margins (and the wheelbase,
      // so the rear axle covers it too).
      const double lo = sec.start_m - config.section_margin_m - wb, hi = sec.end_m + config.section_margin_m + wb;
      std::size_t i0 = n, i1 = 0;
      for (std::size_t i = 0; i < n; ++i)
        if (ch[i] >= lo && ch[i] <= hi) {
          i0 = std::min(i0, i);
          i1 = i;
        }
      if (i0 >= n || i1 <= i0 + 1) continue;  // not on this section
      // Coverage after settling, by both axles.
      const std::size_t s0 = std::min(i0 + settle, i1);
      double cover_lo = -INFINITY, cover_hi = INFINITY;
      for (double offset : hc ? std::vector<double>{0.0, -dir * wb} : std::vector<double>{0.0}) {
        const double a = ch[s0] + offset, b = ch[i1] + offset;
        cover_lo = std::max(cover_lo, std::min(a, b));
        cover_hi = std::min(cover_hi, std::max(a, b));
      }
      const double need_lo = sec.at_road_start() ? sec.start_m + config.road_end_allowance_m
                                                 : sec.start_m - config.min_coverage_margin_m;
      const double need_hi = sec.at_road_end() ? sec.end_m - config.road_end_allowance_m
                                               : sec.end_m + config.min_coverage_margin_m;
      if (cover_lo > need_lo || cover_hi < need_hi) {
        // Partly covered: recording started/ended or the vehicle left the road inside it.
        if (cover_hi > sec.start_m && cover_lo < sec.end_m)
          warn("section " + sec.section_id + " only partly covered (" + std::to_string(cover_lo) + " to " +
               std::to_string(cover_hi) + " m), skipped");
        continue;
      }
      PassSegment s;
      s.pass_id = pass.pass_id();
      s.vehicle_id = pass.vehicle_id;
      s.model = pass.model;
      s.section_id = sec.section_id;
      s.dt_s = dt;
      s.first_sample = span.first_sample + i0;
      const std::size_t a = s.first_sample, m = i1 - i0 + 1;
      s.accel_mps2.assign(pass.accel_z_mps2.begin() + a, pass.accel_z_mps2.begin() + a + m);
      if (hc) s.pitch_rate_radps.assign(pass.pitch_rate_radps.begin() + a, pass.pitch_rate_radps.begin() + a + m);
      s.front_chainage_m.assign(ch.begin() + i0, ch.begin() + i1 + 1);
      s.forward = span.forward;
      s.wheelbase_m = wb;
      s.wheelbase_given = hc && is_given(wheelbase.source);
      s.max_speed_mps = *std::max_element(speed.begin() + a, speed.begin() + a + m);
      s.match_residual_rms_m = span.residual_rms_m;
      out.push_back(std::move(s));
    }
  }
  if (out.empty()) warn("no section fully covered");
  return out;
}

// ---------------------------------------------------------------------------------------
// One section

namespace {

Vehicle nominal_vehicle(const std::string& id, VehicleModel model, double wheelbase_m, const ConsensusOptions& o) {
  Vehicle v;
  v.vehicle_id = id;
  if (model == VehicleModel::half_car) {
    HalfCarParameters p = o.half_car_initial;
    const double f = p.D1_m / p.wheelbase_m();
    p.D1_m = f * wheelbase_m;
    p.D2_m = (1 - f) * wheelbase_m;
    v.parameters = p;
  } else {
    v.parameters = o.sprung_initial;
  }
  return v;
}

// Parameters each vehicle is inverted with before the consensus (its calibration if
// any, else the fleet's nominal vehicle) and the wheelbase that places its rear axle.
struct SectionVehicles {
  std::vector<Vehicle> current;
  std::vector<double> wheelbase_m;
};

SectionVehicles section_vehicles(const SectionEligibility& el, std::span<const PassSegment> segs,
                                 const CalibrationBook& book, const PipelineConfig& config) {
  SectionVehicles out;
  for (const std::string& id : el.vehicle_ids) {
    const auto seg = std::find_if(segs.begin(), segs.end(), [&](const PassSegment& s) { return s.vehicle_id == id; });
    double wheelbase = seg->wheelbase_m;
    const VehicleCalibration* c = book.find(id);
    if (c && c->model == el.model) {
      out.current.push_back(c->parameters);
      if (el.model == VehicleModel::half_car) wheelbase = std::get<HalfCarParameters>(c->parameters.parameters).wheelbase_m();
    } else {
      out.current.push_back(nominal_vehicle(id, el.model, wheelbase, config.consensus));
    }
    out.wheelbase_m.push_back(wheelbase);
  }
  return out;
}

// The profiles of `vehicles` on `data` (evaluate_consensus in FleetData's vehicle order,
// which is first appearance, as in SectionEligibility).
ConsensusResult profiles_with(const FleetData& data, const std::vector<Vehicle>& vehicles,
                              const FleetObjectiveOptions& objective) {
  const FleetObjective obj(data, objective);
  if (data.model == VehicleModel::half_car) {
    std::vector<HalfCarParameters> p;
    for (const auto& v : vehicles) p.push_back(std::get<HalfCarParameters>(v.parameters));
    return evaluate_consensus(obj, p);
  }
  std::vector<double> mk;
  for (const auto& v : vehicles) {
    const auto& sp = std::get<SprungMassParameters>(v.parameters);
    mk.push_back(sp.m_kg / sp.k_N_per_m);
  }
  return evaluate_consensus(obj, mk);
}

// Index of a pass's vehicle among the section's (SectionEligibility::vehicle_ids).
std::size_t vehicle_index(const SectionEligibility& el, const std::string& vehicle_id) {
  return static_cast<std::size_t>(std::find(el.vehicle_ids.begin(), el.vehicle_ids.end(), vehicle_id) -
                                  el.vehicle_ids.begin());
}

// A consensus whose fleet profile is this many times rougher (IRI) than the profile of the
// parameters known before the search is not published (inconsistent_passes) and its
// calibrations are dropped. Why: the normalised J (fleet_objective.h) cannot see a
// parameter set that amplifies every vehicle's profile alike; on the held-out seeds
// 161-190 four mixed fleets settled there with J under max_disagreement (S167: IRI
// 664 m/km against 16.6, 33 x the nominal vehicle's). On the campaign matrix's sections
// solved by a correct consensus the ratio reached 5.4 (seeds 1-12 and 101-190: S157, the
// Table 4 fleet with 4.7 m GNSS error, whose profiles before the registration are smeared;
// docs/decisions.md D30).
constexpr double kMaxIriAmplification = 6.0;

// An earlier estimate of a section's vehicles under which the section's search cost is more
// than this times the cost it found is replaced in the book, not averaged with the new one:
// the two lie in different valleys of the objective, and their mean in neither.
constexpr double kMaxEstimateCostRatio = 2.0;

// IRI of a consensus result's fleet profile over its whole grid, in chainage order.
double grid_iri_m_per_km(const ConsensusResult& c) {
  std::vector<double> d(c.grid_m.size());
  for (std::size_t j = 0; j < d.size(); ++j) d[j] = c.grid_m[j] - c.grid_m.front();
  return iri_m_per_km(d, c.consensus_m);
}

double m_over_k(const Vehicle& v) {
  const auto& sp = std::get<SprungMassParameters>(v.parameters);
  return sp.m_kg / sp.k_N_per_m;
}

// Sprung mass: no usable nominal m/k (the profile x + (m/k) a is dominated by the second
// term when m/k is off), so the uncalibrated vehicles take a preliminary consensus
// (linear least squares, cheap) before the alignment.
void preliminary_sprung_mass(const FleetData& data, const SectionEligibility& el, const PipelineConfig& config,
                             std::vector<Vehicle>& current) {
  ConsensusOptions co = config.consensus;
  co.mode = ConsensusMode::Improved;
  co.anchor_m_over_k_s2.assign(current.size(), std::nullopt);
  for (std::size_t v = 0; v < current.size(); ++v)
    if (el.calibrated[v]) co.anchor_m_over_k_s2[v] = m_over_k(current[v]);
  const ConsensusResult pre = solve_consensus(data, co);
  for (std::size_t v = 0; v < current.size(); ++v)
    if (!el.calibrated[v] && pre.m_over_k_s2[v] > 0) current[v].parameters = SprungMassParameters{pre.m_over_k_s2[v], 1.0};
}

}  // namespace

SectionResult solve_section(const Section& section, std::span<const PassSegment> all_segments,
                            const CalibrationBook& book, const PipelineConfig& config) {
  const auto t0 = std::chrono::steady_clock::now();
  SectionResult r;
  r.section = section;
  r.spacing_m = config.grid_spacing_m;
  const auto drop_profile = [&] {
    r.chainage_m.clear();
    r.elevation_m.clear();
    r.spread_m.clear();
    r.pass_profiles_m.clear();
  };
  const auto finish = [&]() -> SectionResult {
    r.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return std::move(r);
  };
  std::vector<PassSegment> segs;
  for (const auto& s : all_segments)
    if (s.section_id == section.section_id) segs.push_back(s);
  if (segs.empty()) return finish();

  const SectionEligibility el = decide_section_eligibility(segs, book, config);
  std::erase_if(segs, [&](const PassSegment& s) { return s.model != el.model; });
  r.vehicle_ids = el.vehicle_ids;
  r.n_passes = segs.size();
  r.n_vehicles = r.vehicle_ids.size();
  if (el.path == SolvePath::not_enough) {
    r.status = SectionStatus::insufficient_vehicles;
    r.message = el.reason;
    return finish();
  }
  if (el.mixed_models) r.message = el.reason;  // the dropped-model note
  const bool hc = el.model == VehicleModel::half_car;

  try {
    SectionVehicles vehicles = section_vehicles(el, segs, book, config);
    std::vector<FleetPassInput> inputs;
    double vmax = 0;
    for (const auto& s : segs) {
      FleetPassInput in;
      in.vehicle_id = s.vehicle_id;
      in.model = s.model;
      in.dt_s = s.dt_s;
      in.accel_mps2 = s.accel_mps2;
      in.pitch_rate_radps = s.pitch_rate_radps;
      in.front_chainage_m = s.front_chainage_m;
      in.wheelbase_m = hc ? vehicles.wheelbase_m[vehicle_index(el, s.vehicle_id)] : 0.0;
      inputs.push_back(std::move(in));
      vmax = std::max(vmax, s.max_speed_mps);
    }
    FleetConsensusOptions fco;
    fco.consensus = config.consensus;
    fco.consensus.objective.threads = config.threads;
    fco.inverse = inverse_options(config);
    fco.grid_spacing_m = config.grid_spacing_m;
    // The profile band follows the passes' noise floor for half-cars (D28) where nothing
    // else keeps the noise out: every vehicle known, or estimated by a search that takes
    // the noise's spread out (D32). A search that does not (subtract_noise_spread off)
    // finds parameters that already damp the noise at SNR 10 (lengthening the band there
    // moved the IRI up by 2-16 %). A sprung mass's body filters its 1 m band below the
    // criterion even at SNR 100, where its 1 m profile is still the better one.
    const bool all_known = std::all_of(el.vehicle_ids.begin(), el.vehicle_ids.end(), [&](const std::string& id) {
      const VehicleCalibration* c = book.find(id);
      return c && c->known;
    });
    fco.profile_shortest_wavelength_m =
        hc && (all_known || config.consensus.subtract_noise_spread)
            ? noise_adapted_shortest_wavelength_m(inputs, config.shortest_wavelength_m, config.profile_band_min_snr)
            : config.shortest_wavelength_m;
    r.profile_shortest_wavelength_m = fco.profile_shortest_wavelength_m;
    fco.calibration_shortest_wavelength_m = config.calibration_shortest_wavelength_m;
    fco.refine_min_band_snr = config.calibration_refine_min_band_snr;
    fco.calibration_space_band_margin = config.calibration_space_band_margin;
    fco.calibration_longest_wavelength_m = config.calibration_longest_wavelength_m;
    fco.calibration_end_trim_m = config.calibration_end_trim_m;
    fco.calibration_band_edges_m = config.calibration_band_edges_m;
    fco.calibration_bands_min_vehicles = config.calibration_bands_min_vehicles;
    fco.shift_min_band_snr = config.vehicle_shift_min_band_snr;
    fco.max_speed_mps = vmax;
    const FleetDataOptions profile_band = fleet_data_options(inputs, fco, fco.profile_shortest_wavelength_m);

    // Alignment with the parameters known before the consensus (section_alignment.h).
    double iri_before_search = std::numeric_limits<double>::quiet_NaN();
    std::optional<FleetData> fd0;  // before the alignment: its body kinematics serve after it
    std::optional<std::vector<FleetPassInput>> unaligned;  // for a registration again (reregistration_rounds)
    if (config.reregistration_rounds > 0) unaligned = inputs;
    // Round-1 reference candidates: the longest segments of a few vehicles (section_alignment.h).
    std::vector<std::size_t> samples, vehicle;
    std::vector<std::string> pass_id;
    for (const PassSegment& s : segs) {
      samples.push_back(s.accel_mps2.size());
      vehicle.push_back(vehicle_index(el, s.vehicle_id));
      pass_id.push_back(s.pass_id);
    }
    const std::vector<std::size_t> reference =
        reference_candidates(samples, vehicle, pass_id, config.alignment.reference_candidates);
    // The passes' registration from their profiles under `c` (section_alignment.h).
    const auto registration = [&](const ConsensusResult& c) {
      std::vector<std::vector<double>> profiles(segs.size());
      for (std::size_t p = 0; p < segs.size(); ++p) profiles[p] = pass_profile(c.profiles, p, hc);
      // A far offset must leave the pass covering the section and the coverage margin
      // (section_alignment.h step 2b): else the passes' common stretch would not.
      const GridStretch must_cover{section.start_m - config.min_coverage_margin_m - fd0->grid_start_m,
                                   section.end_m + config.min_coverage_margin_m - fd0->grid_start_m};
      return align_section(profiles, fd0->spacing_m, reference, config.alignment, must_cover);
    };
    const auto record_alignments = [&](const std::vector<PassAlignment>& passes) {
      r.alignments = passes;
      for (std::size_t p = 0; p < segs.size(); ++p) {
        r.alignments[p].pass_id = segs[p].pass_id;
        r.alignments[p].vehicle_id = segs[p].vehicle_id;
      }
    };
    if (config.alignment.enabled && segs.size() > 1) {
      fd0 = prepare_fleet_data(inputs, profile_band);
      if (!hc && el.n_calibrated < r.n_vehicles && r.n_vehicles >= 2)
        preliminary_sprung_mass(*fd0, el, config, vehicles.current);
      const ConsensusResult c0 = profiles_with(*fd0, vehicles.current, fco.consensus.objective);
      iri_before_search = grid_iri_m_per_km(c0);
      // A diagnosis may register the passes with other parameters than the search starts
      // from (PipelineConfig::registration_half_car).
      std::vector<Vehicle> registered_with = vehicles.current;
      for (std::size_t v = 0; hc && v < r.n_vehicles; ++v)
        if (const auto it = config.registration_half_car.find(r.vehicle_ids[v]); it != config.registration_half_car.end())
          registered_with[v].parameters = it->second;
      const SectionAlignment alignment =
          config.registration_half_car.empty() ? registration(c0)
                                               : registration(profiles_with(*fd0, registered_with, fco.consensus.objective));
      apply_section_alignment(alignment, fd0->grid_start_m, fd0->spacing_m, inputs);
      record_alignments(alignment.passes);
    } else {
      record_alignments(std::vector<PassAlignment>(segs.size()));
    }

    ConsensusResult cr;
    std::optional<FleetData> twin;  // the passes' noise twins in the profile band (noise_twin.h)
    const auto twin_data = [&]() -> const FleetData& {
      if (!twin) twin = prepare_fleet_data(noise_twin_passes(inputs), profile_band);
      return *twin;
    };
    // The twins through the parameters and shifts the profile is made with: what the sensor
    // noise alone makes of it (the disagreement flag's J, D32; the profile net of it, D44).
    std::optional<ConsensusResult> noise;
    const auto noise_profiles = [&]() -> const ConsensusResult& {
      if (!noise) {
        const FleetObjective twin_objective(twin_data(), fco.consensus.objective);
        noise = hc ? evaluate_consensus(twin_objective, cr.half_car, cr.vehicle_shift_m)
                   : evaluate_consensus(twin_objective, cr.m_over_k_s2);
      }
      return *noise;
    };
    if (el.path == SolvePath::fast_path) {
      const FleetData aligned = fd0 ? realigned_fleet_data(*fd0, inputs, profile_band) : prepare_fleet_data(inputs, profile_band);
      cr = profiles_with(aligned, vehicles.current, fco.consensus.objective);
      if (hc && config.consensus.subtract_noise_spread)
        cr.noise_corrected_objective =
            noise_corrected_objective(FleetObjective(aligned, fco.consensus.objective),
                                      FleetObjective(twin_data(), fco.consensus.objective), cr.profiles,
                                      noise_profiles().profiles);
      r.status = SectionStatus::fast_path;
    } else {
      if (hc) fco.consensus.anchor_half_car.assign(r.n_vehicles, std::nullopt);
      else fco.consensus.anchor_m_over_k_s2.assign(r.n_vehicles, std::nullopt);
      for (std::size_t v = 0; v < r.n_vehicles; ++v) {
        if (!el.calibrated[v]) continue;
        if (hc) fco.consensus.anchor_half_car[v] = std::get<HalfCarParameters>(vehicles.current[v].parameters);
        else fco.consensus.anchor_m_over_k_s2[v] = m_over_k(vehicles.current[v]);
      }
      // Vehicles with an estimate from earlier sections, not yet calibrated: the search also
      // starts from it and keeps the lower cost (consensus.h); an estimate under which this
      // section's cost is kMaxEstimateCostRatio x what the search found is replaced in the
      // book, not averaged (calibration_book.h; docs/decisions.md D36).
      std::vector<std::optional<HalfCarParameters>>& second_start = fco.consensus.half_car_alternative_start;
      second_start.assign(r.n_vehicles, std::nullopt);
      if (hc && config.search_from_estimates) {
        for (std::size_t v = 0; v < r.n_vehicles; ++v) {
          const VehicleCalibration* c = book.find(r.vehicle_ids[v]);
          if (el.calibrated[v] || !c || c->known || c->model != el.model || c->n_sections == 0) continue;
          second_start[v] = std::get<HalfCarParameters>(c->parameters.parameters);
        }
      }
      for (std::size_t v = 0; hc && v < r.n_vehicles; ++v)
        if (const auto it = config.alternative_start_half_car.find(r.vehicle_ids[v]);
            !el.calibrated[v] && it != config.alternative_start_half_car.end())
          second_start[v] = it->second;
      cr = solve_fleet_consensus(inputs, fco);
      // The passes registered again with the parameters found, and the search continued
      // from them, while the profile band's agreement improves (reregistration_rounds, D36).
      for (int round = 0; hc && fd0 && round < config.reregistration_rounds; ++round) {
        std::vector<Vehicle> found = vehicles.current;
        for (std::size_t v = 0; v < r.n_vehicles; ++v) found[v].parameters = cr.half_car[v];
        const SectionAlignment alignment = registration(profiles_with(*fd0, found, fco.consensus.objective));
        std::vector<FleetPassInput> again = *unaligned;
        apply_section_alignment(alignment, fd0->grid_start_m, fd0->spacing_m, again);
        FleetConsensusOptions f1 = fco;
        f1.consensus.half_car_start_templates.clear();
        f1.consensus.half_car_alternative_start.clear();
        f1.consensus.half_car_start.assign(cr.half_car.begin(), cr.half_car.end());
        ConsensusResult cr1 = solve_fleet_consensus(again, f1);
        const auto agreement = [](const ConsensusResult& c) {
          return std::isfinite(c.noise_corrected_objective) ? c.noise_corrected_objective : c.objective;
        };
        if (!(agreement(cr1) < agreement(cr))) break;
        cr1.alternative_start_run = cr.alternative_start_run;
        cr1.alternative_start_kept = cr.alternative_start_kept;
        cr1.alternative_start_cost_ratio = cr.alternative_start_cost_ratio;
        cr = std::move(cr1);
        inputs = std::move(again);
        record_alignments(alignment.passes);
      }
      r.status = SectionStatus::solved;
      // The shift each vehicle's profiles were moved by in the search (consensus.h) is
      // part of its passes' registration.
      if (!cr.vehicle_shift_m.empty())
        for (std::size_t p = 0; p < segs.size(); ++p)
          r.alignments[p].offset_m += cr.vehicle_shift_m[vehicle_index(el, segs[p].vehicle_id)];
      for (std::size_t v = 0; v < r.n_vehicles; ++v) {
        if (el.calibrated[v]) continue;
        VehicleCalibration vc;
        vc.vehicle_id = r.vehicle_ids[v];
        vc.model = el.model;
        vc.parameters.vehicle_id = vc.vehicle_id;
        if (hc) vc.parameters.parameters = cr.half_car[v];
        else vc.parameters.parameters = SprungMassParameters{cr.m_over_k_s2[v], 1.0};
        vc.objective = cr.objective;
        vc.n_sections = 1;
        vc.replaces_entry = second_start[v] && cr.alternative_start_cost_ratio > kMaxEstimateCostRatio;
        r.calibrations.push_back(vc);
      }
    }
    r.objective = cr.objective;
    r.alternative_start_cost_ratio = cr.alternative_start_cost_ratio;
    r.wheel_restart_kept = cr.wheel_restart_kept;
    // The passes' disagreement without what their sensor noise alone makes, where the search
    // took it out (D32): noise is not inconsistency.
    const double disagreement =
        std::isfinite(cr.noise_corrected_objective) ? cr.noise_corrected_objective : cr.objective;
    if (hc && config.max_disagreement > 0 && !(disagreement <= config.max_disagreement)) {
      r.status = SectionStatus::inconsistent_passes;
      r.message += "passes disagree: J = " + std::to_string(disagreement) + " > max_disagreement " +
                   std::to_string(config.max_disagreement);
      r.calibrations.clear();
      return finish();
    }
    const bool half_car_pass_power = hc && !all_known && config.half_car_pass_power.noise_share_from < 1;
    const NoiseCorrection correction = hc && all_known && config.subtract_noise_power ? NoiseCorrection::fleet_noise_power
                                       : !hc && config.sprung_mass_pass_power            ? NoiseCorrection::pass_power
                                       : half_car_pass_power ? NoiseCorrection::pass_power_by_noise_share
                                                             : NoiseCorrection::none;
    if (correction != NoiseCorrection::none || config.report_noise_iri)
      report_section(section, cr, config, r, &noise_profiles(), correction);
    else
      report_section(section, cr, config, r);
    if (r.status == SectionStatus::solved && r.iri_m_per_km > kMaxIriAmplification * iri_before_search) {
      r.status = SectionStatus::inconsistent_passes;
      r.message += "consensus IRI " + std::to_string(r.iri_m_per_km) + " m/km is more than " +
                   std::to_string(kMaxIriAmplification) + " x the " + std::to_string(iri_before_search) +
                   " of the parameters known before the search: parameters that amplify every profile alike";
      r.calibrations.clear();
      r.iri_m_per_km = std::numeric_limits<double>::quiet_NaN();
      drop_profile();
      return finish();
    }
    if (config.iri_interval.enabled) {
      IriIntervalInput in;
      in.consensus = &cr;
      for (std::size_t p = 0; p < segs.size(); ++p) {
        in.pass_vehicle.push_back(vehicle_index(el, segs[p].vehicle_id));
        in.pass_datum_offset_m.push_back(r.alignments[p].valid ? r.alignments[p].offset_m : 0.0);
      }
      in.report_start_m = r.reported_start_m();
      in.report_end_m = r.reported_end_m();
      // The bootstrap's replicates carry the noise; the interval is scaled as the IRI was
      // by taking the noise's power out (D44).
      in.iri_m_per_km = r.iri_with_noise_m_per_km;
      in.grid_spacing_m = config.grid_spacing_m;
      in.drift_cutoff_wavelength_m = config.drift_cutoff_wavelength_m;
      in.iri = config.iri;
      r.iri_interval = iri_interval(section, in, config.iri_interval);
      if (const double net = r.iri_m_per_km / r.iri_with_noise_m_per_km; std::isfinite(net) && net != 1.0)
        for (double* v : {&r.iri_interval.low_m_per_km, &r.iri_interval.high_m_per_km,
                          &r.iri_interval.bootstrap_low_m_per_km, &r.iri_interval.bootstrap_high_m_per_km})
          *v *= net;
    }
    r.flags = section_flags(r, config);
  } catch (const std::exception& e) {
    r.status = SectionStatus::error;
    r.message += e.what();
    drop_profile();
  }
  return finish();
}

// ---------------------------------------------------------------------------------------
// Offline solve

std::map<std::string, std::vector<PassSegment>> group_by_section(std::vector<PassSegment> segments) {
  std::map<std::string, std::vector<PassSegment>> out;
  for (auto& s : segments) out[s.section_id].push_back(std::move(s));
  return out;
}

std::vector<std::string> calibration_order(const RoadNetwork& net,
                                           const std::map<std::string, std::vector<PassSegment>>& by_section) {
  struct Item {
    std::string id;
    std::size_t vehicles, passes, rank;
  };
  std::vector<Item> items;
  const auto all = net.all_sections();
  for (std::size_t k = 0; k < all.size(); ++k) {
    const auto it = by_section.find(all[k].section_id);
    if (it == by_section.end() || it->second.empty()) continue;
    std::set<std::string> v;
    for (const auto& s : it->second) v.insert(s.vehicle_id);
    items.push_back({all[k].section_id, v.size(), it->second.size(), k});
  }
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    if (a.vehicles != b.vehicles) return a.vehicles > b.vehicles;
    if (a.passes != b.passes) return a.passes > b.passes;
    return a.rank < b.rank;
  });
  std::vector<std::string> out;
  for (auto& i : items) out.push_back(std::move(i.id));
  return out;
}

std::map<std::string, std::vector<PassSegment>> segment_passes(const RoadNetwork& net, const std::vector<Pass>& passes,
                                                                PipelineConfig& config, SolveReport& rep) {
  // Half-car wheelbases estimated per vehicle from all its passes (wheelbase.h).
  config = with_vehicle_wheelbase_estimates(config, passes, &rep.warnings);
  rep.passes = passes.size();
  const NetworkProjector projector(net);
  std::vector<PassSegment> all;
  // Appends the pass's segments; true when it has any. Problems go to `warnings` (if set).
  const auto cut = [&](const Pass& p, std::vector<std::string>* warnings) {
    try {
      auto segs = segment_pass(projector, p, config, warnings);
      for (auto& s : segs) all.push_back(std::move(s));
      return !segs.empty();
    } catch (const std::exception& e) {
      if (warnings) warnings->push_back(p.pass_id() + ": " + e.what());
      return false;
    }
  };
  for (const Pass& p : passes)
    if (cut(p, &rep.warnings)) ++rep.passes_matched;
  // Estimated wheelbases corrected against the fleet's road, then confirmed at the
  // corrections (fleet_wheelbase.h); the changed vehicles' passes cut again each time.
  PendingWheelbaseCorrections pending;
  for (int step = 0; config.wheelbase_estimate.fleet_check && step < 2; ++step) {
    const std::set<std::string> changed =
        correct_wheelbases_by_fleet(net, group_by_section(all), config, pending, &rep.warnings);
    if (changed.empty()) break;
    std::erase_if(all, [&](const PassSegment& s) { return changed.count(s.vehicle_id) > 0; });
    for (const Pass& p : passes)
      if (changed.count(p.vehicle_id)) cut(p, nullptr);  // problems were reported by the first cut
  }
  rep.segments = all.size();
  for (const PassSegment& s : all)
    if (s.model == VehicleModel::half_car) rep.wheelbase_m.emplace(s.vehicle_id, s.wheelbase_m);
  return group_by_section(std::move(all));
}

SolveReport solve_offline(const RoadNetwork& net, const std::vector<Pass>& passes, const PipelineConfig& given_config,
                          CalibrationBook& book, const SolveProgress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  SolveReport rep;
  PipelineConfig config = given_config;
  const auto by_section = segment_passes(net, passes, config, rep);
  const auto order = calibration_order(net, by_section);
  std::map<std::string, SectionResult> results;
  std::size_t done = 0;
  for (const auto& id : order) {
    const Section sec = *net.find_section(id);
    results[id] = solve_section(sec, by_section.at(id), book, config);
    merge_calibrations(book, results[id].calibrations);
    ++done;
    if (progress) progress(done, order.size(), id);
  }
  for (const Section& s : net.all_sections()) {
    auto it = results.find(s.section_id);
    if (it != results.end()) rep.sections.push_back(std::move(it->second));
  }
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

}  // namespace roadfleet
