#include "roadfleet/pipeline/section_solver.h"

#include "roadfleet/signal/statistics.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <set>
#include <stdexcept>

#include "roadfleet/consensus/consensus.h"
#include "roadfleet/consensus/fleet_consensus.h"
#include "roadfleet/consensus/fleet_data.h"
#include "roadfleet/consensus/fleet_objective.h"
#include "roadfleet/inverse/chainage_mapping.h"
#include "roadfleet/inverse/drift_removal.h"
#include "roadfleet/passfile/pass_kinematics.h"
#include "roadfleet/pipeline/alignment.h"
#include "roadfleet/pipeline/wheelbase.h"
#include "roadfleet/roughness/iri.h"
#include "roadfleet/roughness/iso8608_class.h"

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
  const std::vector<MatchedSpan> spans = match_pass(projector, pass, config.map_matching);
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
  InverseOptions inv;
  inv.settle_time_s = config.settle_time_s;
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
      s.max_speed_mps = *std::max_element(speed.begin() + a, speed.begin() + a + m);
      s.match_residual_rms_m = span.residual_rms_m;
      out.push_back(std::move(s));
    }
  }
  if (out.empty()) warn("no section fully covered");
  return out;
}

// ---------------------------------------------------------------------------------------
// Calibration book

namespace {

std::vector<double> merge_vector(const Vehicle& v) {
  if (const auto* hc = std::get_if<HalfCarParameters>(&v.parameters)) {
    const auto g = half_car_groups(*hc);
    std::vector<double> out(g.data(), g.data() + g.size());
    out.push_back(hc->ms_kg);
    out.push_back(hc->wheelbase_m());
    return out;
  }
  const auto& sm = std::get<SprungMassParameters>(v.parameters);
  return {sm.m_kg / sm.k_N_per_m};
}

Vehicle from_merge_vector(const std::string& id, VehicleModel model, const std::vector<double>& x) {
  Vehicle v;
  v.vehicle_id = id;
  if (model == VehicleModel::half_car) {
    const Eigen::Map<const Eigen::VectorXd> g(x.data(), kHalfCarGroupCount);
    v.parameters = half_car_from_groups(g, x[kHalfCarGroupCount + 1], x[kHalfCarGroupCount]);
  } else {
    v.parameters = SprungMassParameters{x[0], 1.0};
  }
  return v;
}

}  // namespace

CalibrationBook::CalibrationBook(std::size_t calibrate_sections, CalibrationMerge merge)
    : calibrate_sections_(std::max<std::size_t>(1, calibrate_sections)), merge_(merge) {}

CalibrationBook make_calibration_book(const PipelineConfig& config) {
  return CalibrationBook(config.calibrate_sections, config.calibration_merge);
}

void CalibrationBook::add_known(const Vehicle& vehicle) {
  Entry e;
  e.calibration.vehicle_id = vehicle.vehicle_id;
  e.calibration.model = vehicle.model();
  e.calibration.parameters = vehicle;
  e.calibration.known = true;
  entries_[vehicle.vehicle_id] = std::move(e);
}

void CalibrationBook::update(const VehicleCalibration& estimate) {
  auto it = entries_.find(estimate.vehicle_id);
  if (it != entries_.end() && it->second.calibration.known) return;
  if (it == entries_.end() || it->second.calibration.model != estimate.model) {
    Entry e;
    e.calibration = estimate;
    e.calibration.n_sections = 0;
    e.calibration.known = false;
    it = entries_.insert_or_assign(estimate.vehicle_id, std::move(e)).first;
  }
  Entry& e = it->second;
  std::vector<double> x = merge_vector(estimate.parameters);
  if (merge_ == CalibrationMerge::running_mean && e.calibration.n_sections > 0 && e.sum_groups.size() == x.size()) {
    for (std::size_t i = 0; i < x.size(); ++i) e.sum_groups[i] += x[i];
  } else {
    e.sum_groups = x;
    e.calibration.n_sections = 0;
  }
  ++e.calibration.n_sections;
  if (merge_ == CalibrationMerge::latest) e.calibration.n_sections = std::max<std::size_t>(1, e.calibration.n_sections);
  std::vector<double> mean = e.sum_groups;
  const double w = merge_ == CalibrationMerge::running_mean ? static_cast<double>(e.calibration.n_sections) : 1.0;
  for (double& m : mean) m /= w;
  e.calibration.parameters = from_merge_vector(estimate.vehicle_id, estimate.model, mean);
  e.calibration.objective = estimate.objective;
}

void CalibrationBook::set(const VehicleCalibration& calibration) {
  Entry e;
  e.calibration = calibration;
  if (!calibration.known && calibration.n_sections > 0) {
    e.sum_groups = merge_vector(calibration.parameters);
    for (double& s : e.sum_groups) s *= static_cast<double>(calibration.n_sections);
  }
  entries_[calibration.vehicle_id] = std::move(e);
}

const VehicleCalibration* CalibrationBook::find(std::string_view vehicle_id) const {
  const auto it = entries_.find(vehicle_id);
  return it == entries_.end() ? nullptr : &it->second.calibration;
}

bool CalibrationBook::is_calibrated(std::string_view vehicle_id) const {
  const VehicleCalibration* c = find(vehicle_id);
  return c && (c->known || c->n_sections >= calibrate_sections_);
}

std::vector<VehicleCalibration> CalibrationBook::all() const {
  std::vector<VehicleCalibration> out;
  for (const auto& [id, e] : entries_) out.push_back(e.calibration);
  return out;
}

// ---------------------------------------------------------------------------------------
// One section

namespace {

// Linear interpolation of (grid0 + j h, y_j) at x; NaN outside.
double interp_grid(const std::vector<double>& y, double grid0, double h, double x) {
  const double u = (x - grid0) / h;
  if (!(u >= -1e-9) || u > static_cast<double>(y.size() - 1) + 1e-9) return NAN;
  const std::size_t j = std::min(static_cast<std::size_t>(std::max(0.0, std::floor(u))), y.size() - 2);
  const double w = u - static_cast<double>(j);
  return (1 - w) * y[j] + w * y[j + 1];
}

// Column p of the profile matrix as a per-pass profile (half-car: mean of the axles).
std::vector<double> pass_column(const Eigen::MatrixXd& profiles, std::size_t pass, bool half_car) {
  std::vector<double> out(profiles.rows());
  for (Eigen::Index g = 0; g < profiles.rows(); ++g)
    out[g] = half_car ? 0.5 * (profiles(g, 2 * pass) + profiles(g, 2 * pass + 1)) : profiles(g, pass);
  return out;
}

// The profile shifted so that out(x) = in(x + offset) (NaN where not covered).
// Alignment offsets farther than this from the fleet's median may be false peaks.
constexpr double kOutlierOffset_m = 2.0;

std::vector<double> shifted(const std::vector<double>& in, double h, double offset_m) {
  std::vector<double> out(in.size());
  for (std::size_t j = 0; j < in.size(); ++j) out[j] = interp_grid(in, 0.0, h, static_cast<double>(j) * h + offset_m);
  return out;
}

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

}  // namespace

SectionResult solve_section(const Section& section, std::span<const PassSegment> all_segments, CalibrationBook& book,
                            const PipelineConfig& config) {
  const auto t0 = std::chrono::steady_clock::now();
  SectionResult r;
  r.section = section;
  r.spacing_m = config.grid_spacing_m;
  const auto finish = [&]() -> SectionResult {
    r.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return std::move(r);
  };
  std::vector<PassSegment> segs;
  for (const auto& s : all_segments)
    if (s.section_id == section.section_id) segs.push_back(s);
  if (segs.empty()) return finish();

  // One model per consensus: keep the model with most vehicles.
  {
    std::set<std::string> hc, sm;
    for (const auto& s : segs) (s.model == VehicleModel::half_car ? hc : sm).insert(s.vehicle_id);
    if (!hc.empty() && !sm.empty()) {
      const VehicleModel keep = hc.size() >= sm.size() ? VehicleModel::half_car : VehicleModel::sprung_mass;
      std::erase_if(segs, [&](const PassSegment& s) { return s.model != keep; });
      r.message = "mixed vehicle models: only " + std::string(to_string(keep)) + " passes used; ";
    }
  }
  const VehicleModel model = segs.front().model;
  const bool hc = model == VehicleModel::half_car;
  for (const auto& s : segs)
    if (std::find(r.vehicle_ids.begin(), r.vehicle_ids.end(), s.vehicle_id) == r.vehicle_ids.end())
      r.vehicle_ids.push_back(s.vehicle_id);
  r.n_passes = segs.size();
  r.n_vehicles = r.vehicle_ids.size();

  std::vector<bool> calibrated(r.n_vehicles);
  std::size_t n_calibrated = 0;
  for (std::size_t v = 0; v < r.n_vehicles; ++v) {
    const VehicleCalibration* c = book.find(r.vehicle_ids[v]);
    calibrated[v] = book.is_calibrated(r.vehicle_ids[v]) && c->model == model;
    n_calibrated += calibrated[v];
  }
  const bool fast = config.fast_path && n_calibrated == r.n_vehicles;
  if (!fast && r.n_vehicles < config.min_distinct_vehicles) {
    r.status = kStatusInsufficientVehicles;
    r.message += std::to_string(r.n_vehicles) + " distinct vehicle(s), " +
                 std::to_string(config.min_distinct_vehicles) + " needed (" + std::to_string(n_calibrated) +
                 " calibrated)";
    return finish();
  }
  if (fast && r.n_passes < config.min_fast_path_passes) {
    r.status = kStatusInsufficientVehicles;
    r.message += std::to_string(r.n_passes) + " pass(es) of calibrated vehicles, " +
                 std::to_string(config.min_fast_path_passes) + " needed";
    return finish();
  }

  try {
    // Parameters for the alignment inverse: calibration if any, else nominal.
    const auto vehicle_index = [&](const std::string& id) {
      return static_cast<std::size_t>(std::find(r.vehicle_ids.begin(), r.vehicle_ids.end(), id) - r.vehicle_ids.begin());
    };
    std::vector<double> wheelbase(r.n_vehicles, 0.0);
    std::vector<Vehicle> current(r.n_vehicles);
    for (std::size_t v = 0; v < r.n_vehicles; ++v) {
      const VehicleCalibration* c = book.find(r.vehicle_ids[v]);
      const auto seg = std::find_if(segs.begin(), segs.end(), [&](auto& s) { return s.vehicle_id == r.vehicle_ids[v]; });
      wheelbase[v] = seg->wheelbase_m;
      if (c && c->model == model) {
        current[v] = c->parameters;
        if (hc) wheelbase[v] = std::get<HalfCarParameters>(c->parameters.parameters).wheelbase_m();
      } else {
        current[v] = nominal_vehicle(r.vehicle_ids[v], model, wheelbase[v], config.consensus);
      }
    }

    FleetDataOptions fdo;
    fdo.grid_spacing_m = config.grid_spacing_m;
    fdo.inverse.settle_time_s = config.settle_time_s;
    double vmax = 0;
    for (const auto& s : segs) vmax = std::max(vmax, s.max_speed_mps);
    fdo.inverse.band_limit_cutoff_hz = band_limit_cutoff_hz(vmax * 1.05, config.shortest_wavelength_m);

    std::vector<FleetPassInput> inputs;
    for (const auto& s : segs) {
      FleetPassInput in;
      in.vehicle_id = s.vehicle_id;
      in.model = s.model;
      in.dt_s = s.dt_s;
      in.accel_mps2 = s.accel_mps2;
      in.pitch_rate_radps = s.pitch_rate_radps;
      in.front_chainage_m = s.front_chainage_m;
      in.wheelbase_m = hc ? wheelbase[vehicle_index(s.vehicle_id)] : 0.0;
      inputs.push_back(std::move(in));
    }
    const auto per_vehicle_eval = [&](const FleetObjective& obj) {
      // evaluate_consensus in FleetData's vehicle order (first appearance = ours).
      if (hc) {
        std::vector<HalfCarParameters> p;
        for (const auto& v : current) p.push_back(std::get<HalfCarParameters>(v.parameters));
        return evaluate_consensus(obj, p);
      }
      std::vector<double> mk;
      for (const auto& v : current) {
        const auto& sp = std::get<SprungMassParameters>(v.parameters);
        mk.push_back(sp.m_kg / sp.k_N_per_m);
      }
      return evaluate_consensus(obj, mk);
    };

    // --- alignment
    std::vector<double> offsets(segs.size(), 0.0);
    r.alignments.resize(segs.size());
    for (std::size_t p = 0; p < segs.size(); ++p) {
      r.alignments[p].pass_id = segs[p].pass_id;
      r.alignments[p].vehicle_id = segs[p].vehicle_id;
    }
    if (config.alignment.enabled && segs.size() > 1) {
      const FleetData fd0 = prepare_fleet_data(inputs, fdo);
      // Sprung mass: no usable nominal m/k (the profile x + (m/k) a is dominated by the
      // second term when m/k is off), so the uncalibrated vehicles take a preliminary
      // consensus (linear least squares, cheap) before the alignment.
      if (!hc && n_calibrated < r.n_vehicles && r.n_vehicles >= 2) {
        ConsensusOptions co = config.consensus;
        co.mode = ConsensusMode::Improved;
        co.anchor_m_over_k_s2.assign(r.n_vehicles, std::nullopt);
        for (std::size_t v = 0; v < r.n_vehicles; ++v)
          if (calibrated[v]) {
            const auto& sp = std::get<SprungMassParameters>(current[v].parameters);
            co.anchor_m_over_k_s2[v] = sp.m_kg / sp.k_N_per_m;
          }
        const ConsensusResult pre = solve_consensus(fd0, co);
        for (std::size_t v = 0; v < r.n_vehicles; ++v)
          if (!calibrated[v] && pre.m_over_k_s2[v] > 0) current[v].parameters = SprungMassParameters{pre.m_over_k_s2[v], 1.0};
      }
      FleetObjectiveOptions oo = config.consensus.objective;
      oo.threads = config.threads;
      const FleetObjective obj0(fd0, oo);
      const ConsensusResult c0 = per_vehicle_eval(obj0);
      const double h = fd0.spacing_m;
      std::vector<std::vector<double>> prof(segs.size());
      for (std::size_t p = 0; p < segs.size(); ++p) prof[p] = pass_column(c0.profiles, p, hc);
      // Reference: the longest segment (most samples ~ slowest, least noise per metre).
      std::size_t ref = 0;
      for (std::size_t p = 1; p < segs.size(); ++p)
        if (segs[p].accel_mps2.size() > segs[ref].accel_mps2.size()) ref = p;
      std::vector<double> reference = prof[ref];
      std::vector<AlignmentResult> ar(segs.size());
      for (int round = 0; round < std::max(1, config.alignment.iterations); ++round) {
        for (std::size_t p = 0; p < segs.size(); ++p) {
          ar[p] = align_profiles(reference, prof[p], h, config.alignment.max_lag_m, config.alignment.min_wavelength_m,
                                 config.alignment.max_wavelength_m);
          offsets[p] = ar[p].valid ? ar[p].offset_m : 0.0;
        }
        // Next reference: mean of the aligned profiles.
        std::vector<double> sum(reference.size(), 0.0);
        std::vector<int> cnt(reference.size(), 0);
        for (std::size_t p = 0; p < segs.size(); ++p) {
          const auto s = shifted(prof[p], h, offsets[p]);
          for (std::size_t j = 0; j < s.size(); ++j)
            if (std::isfinite(s[j])) {
              sum[j] += s[j];
              ++cnt[j];
            }
        }
        for (std::size_t j = 0; j < sum.size(); ++j) reference[j] = cnt[j] ? sum[j] / cnt[j] : NAN;
      }
      // A false correlation peak puts a pass metres away from the rest while map matching
      // leaves the passes within about a metre of each other: an offset far from the
      // fleet's median found with a weaker correlation than the fleet's median is
      // searched again in a narrow window around the median. (A pass that is really
      // shifted correlates as well as the others at its offset, and keeps it.)
      {
        std::vector<double> valid_offsets, correlations;
        for (std::size_t p = 0; p < segs.size(); ++p)
          if (ar[p].valid) valid_offsets.push_back(offsets[p]), correlations.push_back(ar[p].correlation);
        if (valid_offsets.size() >= 3) {
          const double median_offset = median(valid_offsets), median_correlation = median(correlations);
          std::vector<double> deviation;
          for (double o : valid_offsets) deviation.push_back(std::abs(o - median_offset));
          const double limit = std::max(kOutlierOffset_m, 4.0 * 1.4826 * median(deviation));
          for (std::size_t p = 0; p < segs.size(); ++p) {
            if (!ar[p].valid || std::abs(offsets[p] - median_offset) <= limit || ar[p].correlation >= median_correlation)
              continue;
            AlignmentResult again = align_profiles(reference, shifted(prof[p], h, median_offset), h, kOutlierOffset_m,
                                                   config.alignment.min_wavelength_m, config.alignment.max_wavelength_m);
            if (!again.valid) continue;
            again.offset_m += median_offset;
            ar[p] = again;
            offsets[p] = again.offset_m;
          }
        }
      }
      // Datum: each pass's map-matched chainage errs by ~0.3-0.5 m (3 m GPS over tens
      // of fixes), independently of the others, so the fleet's mean offset is the best
      // absolute chainage the GPS gives; the mean (variance pi/2 smaller than the
      // median's) over the passes within kOutlierOffset_m of the median, so one pass far
      // off does not move it.
      std::vector<double> valid_offsets;
      for (std::size_t p = 0; p < segs.size(); ++p)
        if (ar[p].valid) valid_offsets.push_back(offsets[p]);
      double mean_off = 0.0;
      if (!valid_offsets.empty()) {
        const double median_offset = median(valid_offsets);
        std::vector<double> inliers;
        for (double o : valid_offsets)
          if (std::abs(o - median_offset) <= kOutlierOffset_m) inliers.push_back(o);
        mean_off = mean(inliers);
      }
      for (std::size_t p = 0; p < segs.size(); ++p) {
        // Residual offset along the pass against the mean of the aligned passes, in the
        // aligned frame x = c - offset; then the datum.
        const std::vector<double> residual =
            align_profiles_windowed(reference, shifted(prof[p], h, offsets[p]), h, config.alignment.windowed);
        const double grid0 = fd0.grid_start_m;
        for (double& c : inputs[p].front_chainage_m) {
          const double x = c - offsets[p];
          const auto j = static_cast<std::ptrdiff_t>(std::lround((x - grid0) / h));
          const double rj = residual.empty() ? 0.0 : residual[std::clamp<std::ptrdiff_t>(j, 0, static_cast<std::ptrdiff_t>(residual.size()) - 1)];
          c = x - rj + (ar[p].valid ? mean_off : 0.0);
        }
        if (ar[p].valid) offsets[p] -= mean_off;
        r.alignments[p].offset_m = offsets[p];
        r.alignments[p].correlation = ar[p].correlation;
        r.alignments[p].valid = ar[p].valid;
      }
    }

    // --- consensus or fast path
    const FleetData fd = prepare_fleet_data(inputs, fdo);
    FleetObjectiveOptions oo = config.consensus.objective;
    oo.threads = config.threads;
    ConsensusResult cr;
    if (fast) {
      const FleetObjective obj(fd, oo);
      cr = per_vehicle_eval(obj);
      r.status = kStatusFastPath;
    } else {
      ConsensusOptions co = config.consensus;
      co.objective = oo;
      if (hc) co.anchor_half_car.assign(r.n_vehicles, std::nullopt);
      else co.anchor_m_over_k_s2.assign(r.n_vehicles, std::nullopt);
      for (std::size_t v = 0; v < r.n_vehicles; ++v) {
        if (!calibrated[v]) continue;
        if (hc) co.anchor_half_car[v] = std::get<HalfCarParameters>(current[v].parameters);
        else {
          const auto& sp = std::get<SprungMassParameters>(current[v].parameters);
          co.anchor_m_over_k_s2[v] = sp.m_kg / sp.k_N_per_m;
        }
      }
      if (config.calibration_shortest_wavelength_m > 0 &&
          config.calibration_shortest_wavelength_m != config.shortest_wavelength_m) {
        FleetDataOptions calibration = fdo;
        calibration.inverse.band_limit_cutoff_hz =
            band_limit_cutoff_hz(vmax * 1.05, config.calibration_shortest_wavelength_m);
        cr = solve_consensus_two_band(fd, prepare_fleet_data(inputs, calibration), co);
      } else {
        cr = solve_consensus(fd, co);
      }
      r.status = kStatusSolved;
      for (std::size_t v = 0; v < r.n_vehicles; ++v) {
        if (calibrated[v]) continue;
        VehicleCalibration vc;
        vc.vehicle_id = r.vehicle_ids[v];
        vc.model = model;
        vc.parameters.vehicle_id = vc.vehicle_id;
        if (hc) vc.parameters.parameters = cr.half_car[v];
        else vc.parameters.parameters = SprungMassParameters{cr.m_over_k_s2[v], 1.0};
        vc.objective = cr.objective;
        vc.n_sections = 1;
        book.update(vc);
        r.calibrations.push_back(vc);
      }
    }
    r.objective = cr.objective;

    // --- profiles: mean of the detrended profiles, drift removed, on the section grid
    const std::size_t G = fd.grid_size, P = segs.size();
    const double h = fd.spacing_m;
    std::vector<double> mean(G, 0.0);
    for (std::size_t g = 0; g < G; ++g) mean[g] = cr.profiles.row(static_cast<Eigen::Index>(g)).mean();
    const std::vector<double> consensus = remove_drift(mean, h, config.drift_cutoff_wavelength_m);
    std::vector<std::vector<double>> passes(P);
    for (std::size_t p = 0; p < P; ++p)
      passes[p] = remove_drift(pass_column(cr.profiles, p, hc), h, config.drift_cutoff_wavelength_m);

    // Reported on the section, or at a road end on what every pass covers of it.
    const double grid_lo = fd.grid_start_m, grid_hi = fd.grid_start_m + h * static_cast<double>(G - 1);
    const double report_lo = section.at_road_start() ? std::max(section.start_m, grid_lo) : section.start_m;
    const double report_hi = section.at_road_end() ? std::min(section.end_m, grid_hi) : section.end_m;
    if (!(report_hi - report_lo >= section.length_m() - 2 * config.road_end_allowance_m - 1e-9))
      throw std::runtime_error("the passes' common stretch does not cover the section (" + std::to_string(grid_lo) +
                               " to " + std::to_string(grid_hi) + " m)");
    const std::size_t n = static_cast<std::size_t>(std::floor((report_hi - report_lo) / h + 1e-9)) + 1;
    r.chainage_m.resize(n);
    r.elevation_m.resize(n);
    r.spread_m.resize(n);
    r.pass_profiles_m.assign(P, std::vector<double>(n));
    for (std::size_t j = 0; j < n; ++j) {
      const double x = std::min(report_lo + static_cast<double>(j) * h, report_hi);
      r.chainage_m[j] = x;
      r.elevation_m[j] = interp_grid(consensus, fd.grid_start_m, h, x);
      r.spread_m[j] = interp_grid(cr.spread_m, fd.grid_start_m, h, x);
      for (std::size_t p = 0; p < P; ++p) r.pass_profiles_m[p][j] = interp_grid(passes[p], fd.grid_start_m, h, x);
    }
    for (double e : r.elevation_m)
      if (!std::isfinite(e))
        throw std::runtime_error("the passes' common stretch does not cover the section (" +
                                 std::to_string(fd.grid_start_m) + " to " +
                                 std::to_string(fd.grid_start_m + h * static_cast<double>(G - 1)) + " m)");

    // --- IRI in the direction of travel; ISO 8608 class
    std::vector<double> dist(n), elev(n);
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t k = section.direction == TravelDirection::forward ? j : n - 1 - j;
      dist[j] = section.direction == TravelDirection::forward ? r.chainage_m[k] - report_lo : report_hi - r.chainage_m[k];
      elev[j] = r.elevation_m[k];
    }
    r.iri_m_per_km = iri_m_per_km(dist, elev, config.iri);
    try {
      // Fit only where the band limit left the spectrum intact (gain ~1 below half the
      // cut-off wavenumber 1 / shortest_wavelength).
      Iso8608FitOptions io = config.iso8608;
      io.max_frequency_cycles_per_m = std::min(io.max_frequency_cycles_per_m, 0.5 / config.shortest_wavelength_m);
      const Iso8608Estimate est = estimate_iso8608_class(r.elevation_m, h, io);
      r.gd_n0_m3 = est.gd_n0_m3;
      r.iso_class = est.iso_class;
    } catch (const std::exception& e) {
      r.message += std::string("ISO 8608 class: ") + e.what();
    }
  } catch (const std::exception& e) {
    r.status = kStatusError;
    r.message += e.what();
    r.chainage_m.clear();
    r.elevation_m.clear();
    r.spread_m.clear();
    r.pass_profiles_m.clear();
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

SolveReport solve_offline(const RoadNetwork& net, const std::vector<Pass>& passes, const PipelineConfig& given_config,
                          CalibrationBook& book, const SolveProgress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  SolveReport rep;
  // Half-car wheelbases estimated per vehicle from all its passes (wheelbase.h).
  const PipelineConfig config = with_vehicle_wheelbase_estimates(given_config, passes, &rep.warnings);
  rep.passes = passes.size();
  const NetworkProjector projector(net);
  std::vector<PassSegment> all;
  for (const Pass& p : passes) {
    try {
      auto segs = segment_pass(projector, p, config, &rep.warnings);
      if (!segs.empty()) ++rep.passes_matched;
      for (auto& s : segs) all.push_back(std::move(s));
    } catch (const std::exception& e) {
      rep.warnings.push_back(p.pass_id() + ": " + e.what());
    }
  }
  rep.segments = all.size();
  const auto by_section = group_by_section(std::move(all));
  const auto order = calibration_order(net, by_section);
  std::map<std::string, SectionResult> results;
  std::size_t done = 0;
  for (const auto& id : order) {
    const Section sec = *net.find_section(id);
    results[id] = solve_section(sec, by_section.at(id), book, config);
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
