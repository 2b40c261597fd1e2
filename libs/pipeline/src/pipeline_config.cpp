#include "roadfleet/pipeline/pipeline_config.h"

#include <set>

#include "roadfleet/vehicle/reference_vehicles.h"
#include "roadfleet/yaml_file/yaml_file.h"
#include <stdexcept>

namespace roadfleet {

namespace {

struct Reader {
  std::string source;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::runtime_error(source + ": " + key + ": " + what);
  }
  void check_keys(const YAML::Node& n, const std::string& prefix, const std::set<std::string>& allowed) const {
    if (!n.IsMap()) fail(prefix.empty() ? "(top level)" : prefix, "expected a mapping");
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      if (!allowed.count(k)) fail(prefix.empty() ? k : prefix + "." + k, "unknown key");
    }
  }
  template <class T>
  void get(const YAML::Node& n, const std::string& prefix, const char* key, T& out) const {
    const YAML::Node v = n[key];
    if (!v) return;
    const std::string full = prefix.empty() ? key : prefix + "." + key;
    try {
      out = v.as<T>();
    } catch (const YAML::Exception&) {
      fail(full, "invalid value '" + v.as<std::string>("?") + "'");
    }
  }
  void positive(const std::string& key, double v) const {
    if (!(v > 0)) fail(key, "must be > 0");
  }
};

}  // namespace

ConsensusOptions nominal_consensus_options() {
  ConsensusOptions o;
  o.half_car_initial = kTable1HalfCar;
  o.half_car_start_templates = {kNominalCar, kNominalVan, kNominalBus};
  o.sprung_initial = kFigure3SprungMass;
  return o;
}

PipelineConfig parse_pipeline_config(const YAML::Node& node, const std::string& source) {
  PipelineConfig c;
  if (!node || node.IsNull()) return c;
  const Reader r{source};
  r.check_keys(node, "",
               {"grid_spacing_m", "section_margin_m", "min_coverage_margin_m", "road_end_allowance_m", "min_distinct_vehicles",
                "map_matching", "shortest_wavelength_m", "profile_band_min_snr", "subtract_noise_power", "sprung_mass_pass_power", "half_car_pass_power", "calibration_shortest_wavelength_m", "calibration_refine_min_band_snr", "calibration_space_band_margin", "calibration_longest_wavelength_m", "calibration_end_trim_m", "calibration_band_edges_m", "calibration_bands_min_vehicles", "vehicle_shift_min_band_snr", "settle_time_s", "newmark_gamma", "drift_cutoff_wavelength_m", "consensus",
                "alignment", "iri", "default_wheelbase_m", "wheelbase_m", "wheelbase_estimate", "fast_path", "min_fast_path_passes", "max_disagreement", "calibration_merge",
                "calibrate_sections", "search_from_estimates", "reregistration_rounds", "threads", "iri_interval", "interval_min_vehicles", "max_relative_interval_width",
                "junction_tolerance_m", "junction_continuation_m"});
  r.get(node, "", "grid_spacing_m", c.grid_spacing_m);
  r.positive("grid_spacing_m", c.grid_spacing_m);
  r.get(node, "", "section_margin_m", c.section_margin_m);
  if (c.section_margin_m < 0) r.fail("section_margin_m", "must be >= 0");
  r.get(node, "", "min_coverage_margin_m", c.min_coverage_margin_m);
  r.get(node, "", "road_end_allowance_m", c.road_end_allowance_m);
  if (c.road_end_allowance_m < 0) r.fail("road_end_allowance_m", "must be >= 0");
  r.get(node, "", "min_distinct_vehicles", c.min_distinct_vehicles);
  if (c.min_distinct_vehicles < 1) r.fail("min_distinct_vehicles", "must be >= 1");
  r.get(node, "", "shortest_wavelength_m", c.shortest_wavelength_m);
  r.positive("shortest_wavelength_m", c.shortest_wavelength_m);
  r.get(node, "", "profile_band_min_snr", c.profile_band_min_snr);
  r.get(node, "", "subtract_noise_power", c.subtract_noise_power);
  r.get(node, "", "sprung_mass_pass_power", c.sprung_mass_pass_power);
  if (const auto w = node["half_car_pass_power"]) {
    const std::string p = "half_car_pass_power";
    r.check_keys(w, p, {"noise_share_from", "noise_share_to"});
    auto& o = c.half_car_pass_power;
    r.get(w, p, "noise_share_from", o.noise_share_from);
    r.get(w, p, "noise_share_to", o.noise_share_to);
    if (!(o.noise_share_from >= 0)) r.fail(p + ".noise_share_from", "must be >= 0 (>= 1: off)");
    if (o.noise_share_from < 1 && !(o.noise_share_to > o.noise_share_from))
      r.fail(p + ".noise_share_to", "must be > noise_share_from (unless noise_share_from >= 1: off)");
  }
  if (!(c.profile_band_min_snr >= 0)) r.fail("profile_band_min_snr", "must be >= 0");
  r.get(node, "", "calibration_shortest_wavelength_m", c.calibration_shortest_wavelength_m);
  if (c.calibration_shortest_wavelength_m < 0) r.fail("calibration_shortest_wavelength_m", "must be >= 0");
  r.get(node, "", "calibration_refine_min_band_snr", c.calibration_refine_min_band_snr);
  if (!(c.calibration_refine_min_band_snr >= 0)) r.fail("calibration_refine_min_band_snr", "must be >= 0");
  r.get(node, "", "calibration_space_band_margin", c.calibration_space_band_margin);
  if (!(c.calibration_space_band_margin == 0 || c.calibration_space_band_margin >= 1))
    r.fail("calibration_space_band_margin", "must be 0 (off) or >= 1");
  r.get(node, "", "calibration_longest_wavelength_m", c.calibration_longest_wavelength_m);
  if (!(c.calibration_longest_wavelength_m == 0 || c.calibration_longest_wavelength_m >= 30))
    r.fail("calibration_longest_wavelength_m", "must be 0 (off) or >= 30 (the IRI band reaches 30 m)");
  r.get(node, "", "calibration_end_trim_m", c.calibration_end_trim_m);
  if (!(c.calibration_end_trim_m >= 0)) r.fail("calibration_end_trim_m", "must be >= 0");
  if (const auto n = node["calibration_band_edges_m"]) {
    try {
      c.calibration_band_edges_m = n.as<std::vector<double>>();
    } catch (const YAML::Exception&) {
      r.fail("calibration_band_edges_m", "expected a list of wavelengths (m)");
    }
    if (!valid_band_edges(c.calibration_band_edges_m, 0.0))
      r.fail("calibration_band_edges_m", "expected [] or >= 2 increasing wavelengths > 0");
  }
  r.get(node, "", "calibration_bands_min_vehicles", c.calibration_bands_min_vehicles);
  r.get(node, "", "vehicle_shift_min_band_snr", c.vehicle_shift_min_band_snr);
  if (!(c.vehicle_shift_min_band_snr >= 0)) r.fail("vehicle_shift_min_band_snr", "must be >= 0");
  r.get(node, "", "settle_time_s", c.settle_time_s);
  if (c.settle_time_s < 0) r.fail("settle_time_s", "must be >= 0");
  r.get(node, "", "newmark_gamma", c.newmark_gamma);
  if (!(c.newmark_gamma > 0.5 && c.newmark_gamma <= 1.0)) r.fail("newmark_gamma", "expected 0.5 < gamma <= 1 (0.5 never forgets the unknown start)");
  r.get(node, "", "drift_cutoff_wavelength_m", c.drift_cutoff_wavelength_m);
  r.positive("drift_cutoff_wavelength_m", c.drift_cutoff_wavelength_m);
  r.get(node, "", "default_wheelbase_m", c.default_wheelbase_m);
  r.positive("default_wheelbase_m", c.default_wheelbase_m);
  r.get(node, "", "fast_path", c.fast_path);
  r.get(node, "", "min_fast_path_passes", c.min_fast_path_passes);
  if (c.min_fast_path_passes < 1) r.fail("min_fast_path_passes", "must be >= 1");
  r.get(node, "", "max_disagreement", c.max_disagreement);
  if (!(c.max_disagreement >= 0)) r.fail("max_disagreement", "must be >= 0");
  r.get(node, "", "calibrate_sections", c.calibrate_sections);
  r.get(node, "", "search_from_estimates", c.search_from_estimates);
  r.get(node, "", "reregistration_rounds", c.reregistration_rounds);
  if (c.reregistration_rounds < 0) r.fail("reregistration_rounds", "must be >= 0 (0: off)");
  r.get(node, "", "interval_min_vehicles", c.interval_min_vehicles);
  r.get(node, "", "max_relative_interval_width", c.max_relative_interval_width);
  if (!(c.max_relative_interval_width > 0)) r.fail("max_relative_interval_width", "must be > 0");
  r.get(node, "", "junction_tolerance_m", c.junction.tolerance_m);
  if (!(c.junction.tolerance_m >= 0)) r.fail("junction_tolerance_m", "must be >= 0");
  r.get(node, "", "junction_continuation_m", c.junction.continuation_m);
  if (!(c.junction.continuation_m >= 0)) r.fail("junction_continuation_m", "must be >= 0 (0: off)");
  if (const auto w = node["iri_interval"]) {
    r.check_keys(w, "iri_interval", {"enabled", "level", "replicates", "model_error_low", "model_error_high", "seed"});
    auto& o = c.iri_interval;
    const std::string p = "iri_interval";
    r.get(w, p, "enabled", o.enabled);
    r.get(w, p, "level", o.level);
    if (!(o.level > 0 && o.level < 1)) r.fail(p + ".level", "must be in (0, 1)");
    r.get(w, p, "replicates", o.replicates);
    if (o.replicates < 20) r.fail(p + ".replicates", "must be >= 20");
    r.get(w, p, "model_error_low", o.model_error_low);
    if (!(o.model_error_low >= 0 && o.model_error_low < 1)) r.fail(p + ".model_error_low", "must be in [0, 1)");
    r.get(w, p, "model_error_high", o.model_error_high);
    if (!(o.model_error_high >= 0)) r.fail(p + ".model_error_high", "must be >= 0");
    r.get(w, p, "seed", o.seed);
  }
  r.get(node, "", "threads", c.threads);
  if (const auto m = node["calibration_merge"]) {
    const std::string s = m.as<std::string>("");
    if (s == "running_mean") c.calibration_merge = CalibrationMerge::running_mean;
    else if (s == "latest") c.calibration_merge = CalibrationMerge::latest;
    else r.fail("calibration_merge", "expected running_mean or latest, got '" + s + "'");
  }
  if (const auto w = node["wheelbase_m"]) {
    if (!w.IsMap()) r.fail("wheelbase_m", "expected a mapping vehicle_id: metres");
    for (const auto& kv : w) {
      const std::string id = kv.first.as<std::string>();
      double v = 0;
      try {
        v = kv.second.as<double>();
      } catch (const YAML::Exception&) {
        r.fail("wheelbase_m." + id, "must be a number");
      }
      r.positive("wheelbase_m." + id, v);
      c.wheelbase_m[id] = v;
    }
  }
  if (const auto w = node["wheelbase_estimate"]) {
    r.check_keys(w, "wheelbase_estimate",
                 {"enabled", "min_wheelbase_m", "max_wheelbase_m", "min_wavelength_m", "max_wavelength_m",
                  "grid_spacing_m", "shortest_wavelength_m", "iterations", "window_m", "min_correlation",
                  "min_distance_m", "disagreement", "fleet_check", "fleet_min_correction", "fleet_confirm_tolerance", "fleet_resolve_correction",
                  "fleet_agreement_m"});
    auto& o = c.wheelbase_estimate;
    const std::string p = "wheelbase_estimate";
    r.get(w, p, "enabled", o.enabled);
    r.get(w, p, "min_wheelbase_m", o.min_wheelbase_m);
    r.get(w, p, "max_wheelbase_m", o.max_wheelbase_m);
    r.get(w, p, "min_wavelength_m", o.min_wavelength_m);
    r.get(w, p, "max_wavelength_m", o.max_wavelength_m);
    r.get(w, p, "grid_spacing_m", o.grid_spacing_m);
    r.get(w, p, "shortest_wavelength_m", o.shortest_wavelength_m);
    r.get(w, p, "iterations", o.iterations);
    r.get(w, p, "window_m", o.window_m);
    r.get(w, p, "min_correlation", o.min_correlation);
    r.get(w, p, "min_distance_m", o.min_distance_m);
    r.get(w, p, "disagreement", o.disagreement);
    r.get(w, p, "fleet_check", o.fleet_check);
    r.get(w, p, "fleet_confirm_tolerance", o.fleet_confirm_tolerance);
    r.get(w, p, "fleet_min_correction", o.fleet_min_correction);
    r.get(w, p, "fleet_resolve_correction", o.fleet_resolve_correction);
    r.get(w, p, "fleet_agreement_m", o.fleet_agreement_m);
    r.positive(p + ".min_wheelbase_m", o.min_wheelbase_m);
    if (!(o.max_wheelbase_m > o.min_wheelbase_m)) r.fail(p + ".max_wheelbase_m", "must be > min_wheelbase_m");
    if (!(o.min_wavelength_m > 0) || !(o.max_wavelength_m > o.min_wavelength_m))
      r.fail(p + ".min_wavelength_m", "need 0 < min_wavelength_m < max_wavelength_m");
    r.positive(p + ".grid_spacing_m", o.grid_spacing_m);
    r.positive(p + ".shortest_wavelength_m", o.shortest_wavelength_m);
    if (o.iterations < 1) r.fail(p + ".iterations", "must be >= 1");
    r.positive(p + ".window_m", o.window_m);
    r.positive(p + ".disagreement", o.disagreement);
    r.positive(p + ".fleet_confirm_tolerance", o.fleet_confirm_tolerance);
    if (!(o.fleet_min_correction >= 0)) r.fail(p + ".fleet_min_correction", "must be >= 0");
    if (!(o.fleet_resolve_correction >= 0)) r.fail(p + ".fleet_resolve_correction", "must be >= 0");
    r.positive(p + ".fleet_agreement_m", o.fleet_agreement_m);
  }
  if (const auto m = node["map_matching"]) {
    r.check_keys(m, "map_matching",
                 {"max_lateral_m", "min_fixes", "min_progress_m", "off_road_fixes_to_split", "outlier_sigmas",
                  "lateral_outlier_sigmas", "min_sigma_m", "speed_error_mps", "fit_speed_scale", "max_speed_scale_error"});
    auto& o = c.map_matching;
    r.get(m, "map_matching", "max_lateral_m", o.max_lateral_m);
    r.get(m, "map_matching", "min_fixes", o.min_fixes);
    r.get(m, "map_matching", "min_progress_m", o.min_progress_m);
    r.get(m, "map_matching", "off_road_fixes_to_split", o.off_road_fixes_to_split);
    r.get(m, "map_matching", "outlier_sigmas", o.outlier_sigmas);
    r.get(m, "map_matching", "lateral_outlier_sigmas", o.lateral_outlier_sigmas);
    r.get(m, "map_matching", "min_sigma_m", o.min_sigma_m);
    r.get(m, "map_matching", "speed_error_mps", o.speed_error_mps);
    r.get(m, "map_matching", "fit_speed_scale", o.fit_speed_scale);
    r.get(m, "map_matching", "max_speed_scale_error", o.max_speed_scale_error);
  }
  if (const auto a = node["alignment"]) {
    r.check_keys(a, "alignment",
                 {"enabled", "max_lag_m", "far_max_lag_m", "min_wavelength_m", "max_wavelength_m", "coarse_min_wavelength_m",
                  "coarse_max_wavelength_m", "fine_max_lag_m", "iterations", "window_m",
                  "window_step_m", "window_max_lag_m", "window_min_correlation", "reference_candidates"});
    r.get(a, "alignment", "window_m", c.alignment.windowed.window_m);
    r.get(a, "alignment", "window_step_m", c.alignment.windowed.step_m);
    r.get(a, "alignment", "window_max_lag_m", c.alignment.windowed.max_lag_m);
    r.get(a, "alignment", "window_min_correlation", c.alignment.windowed.min_correlation);
    if (c.alignment.windowed.window_m < 0) r.fail("alignment.window_m", "must be >= 0 (0: off)");
    auto& o = c.alignment;
    r.get(a, "alignment", "enabled", o.enabled);
    r.get(a, "alignment", "max_lag_m", o.max_lag_m);
    r.get(a, "alignment", "far_max_lag_m", o.far_max_lag_m);
    r.get(a, "alignment", "min_wavelength_m", o.min_wavelength_m);
    r.get(a, "alignment", "max_wavelength_m", o.max_wavelength_m);
    r.get(a, "alignment", "coarse_min_wavelength_m", o.coarse_min_wavelength_m);
    r.get(a, "alignment", "coarse_max_wavelength_m", o.coarse_max_wavelength_m);
    r.get(a, "alignment", "fine_max_lag_m", o.fine_max_lag_m);
    if (o.coarse_min_wavelength_m != 0 && !(o.coarse_min_wavelength_m > 0 && o.coarse_max_wavelength_m > o.coarse_min_wavelength_m))
      r.fail("alignment.coarse_min_wavelength_m", "need 0 (off) or 0 < coarse_min_wavelength_m < coarse_max_wavelength_m");
    r.positive("alignment.fine_max_lag_m", o.fine_max_lag_m);
    r.get(a, "alignment", "iterations", o.iterations);
    r.get(a, "alignment", "reference_candidates", o.reference_candidates);
    if (o.reference_candidates < 1) r.fail("alignment.reference_candidates", "must be >= 1");
    r.positive("alignment.max_lag_m", o.max_lag_m);
    if (o.far_max_lag_m != 0 && !(o.far_max_lag_m > o.max_lag_m))
      r.fail("alignment.far_max_lag_m", "must be 0 (off) or > max_lag_m");
    if (!(o.max_wavelength_m > o.min_wavelength_m) || !(o.min_wavelength_m > 0))
      r.fail("alignment.min_wavelength_m", "need 0 < min_wavelength_m < max_wavelength_m");
  }
  if (const auto i = node["iri"]) {
    r.check_keys(i, "iri", {"speed_mps", "initial_slope_length_m", "smoothing", "moving_average_base_m"});
    r.get(i, "iri", "speed_mps", c.iri.speed_mps);
    r.get(i, "iri", "initial_slope_length_m", c.iri.initial_slope_length_m);
    r.get(i, "iri", "moving_average_base_m", c.iri.moving_average_base_m);
    if (const auto s = i["smoothing"]) {
      const std::string v = s.as<std::string>("");
      if (v == "astm") c.iri.smoothing = IriSmoothing::Astm;
      else if (v == "reference_sample_mean") c.iri.smoothing = IriSmoothing::ReferenceSampleMean;
      else if (v == "none") c.iri.smoothing = IriSmoothing::None;
      else r.fail("iri.smoothing", "expected astm, reference_sample_mean or none, got '" + v + "'");
    }
  }
  if (const auto k = node["consensus"]) {
    r.check_keys(k, "consensus",
                 {"mode", "refine", "refine_max_iterations", "improved_ce_generations", "improved_ce_population",
                  "detrend", "plausibility_weight", "plausible_ranges", "subtract_noise_spread", "cross_entropy_population",
                  "cross_entropy_generations", "seed", "half_car_initial", "half_car_start_templates", "half_car_wheel_restart",
                  "sprung_initial"});
    auto& o = c.consensus;
    // Starting point of the search: the nominal vehicle of the fleet's class, with the
    // parameter names of the vehicle YAML (docs/formats.md).
    const auto read_half_car = [&](const YAML::Node& n, const std::string& path, HalfCarParameters& p) {
      r.check_keys(n, path, std::set<std::string>(kHalfCarParameterNames.begin(), kHalfCarParameterNames.end()));
      auto a = to_array(p);
      for (std::size_t i = 0; i < a.size(); ++i) r.get(n, path, std::string(kHalfCarParameterNames[i]).c_str(), a[i]);
      p = half_car_from_array(a);
      try {
        validate(p);
      } catch (const std::invalid_argument& e) {
        r.fail(path, e.what());
      }
    };
    if (const auto n = k["half_car_initial"]) read_half_car(n, "consensus.half_car_initial", o.half_car_initial);
    if (const auto n = k["half_car_start_templates"]) {
      if (!n.IsSequence()) r.fail("consensus.half_car_start_templates", "expected a list of half-car parameter maps");
      o.half_car_start_templates.clear();
      for (std::size_t i = 0; i < n.size(); ++i) {
        HalfCarParameters p = o.half_car_initial;
        read_half_car(n[i], "consensus.half_car_start_templates[" + std::to_string(i) + "]", p);
        o.half_car_start_templates.push_back(p);
      }
    }
    if (const auto n = k["sprung_initial"]) {
      r.check_keys(n, "consensus.sprung_initial", {"m_kg", "k_N_per_m"});
      r.get(n, "consensus.sprung_initial", "m_kg", o.sprung_initial.m_kg);
      r.get(n, "consensus.sprung_initial", "k_N_per_m", o.sprung_initial.k_N_per_m);
      try {
        validate(o.sprung_initial);
      } catch (const std::invalid_argument& e) {
        r.fail("consensus.sprung_initial", e.what());
      }
    }
    if (const auto m = k["mode"]) {
      const std::string v = m.as<std::string>("");
      if (v == "improved") o.mode = ConsensusMode::Improved;
      else if (v == "paper") o.mode = ConsensusMode::PaperCrossEntropy;
      else r.fail("consensus.mode", "expected improved or paper, got '" + v + "'");
    }
    if (const auto m = k["refine"]) {
      const std::string v = m.as<std::string>("");
      if (v == "levenberg_marquardt") o.refine = HalfCarRefine::LevenbergMarquardt;
      else if (v == "nelder_mead") o.refine = HalfCarRefine::NelderMead;
      else if (v == "none") o.refine = HalfCarRefine::None;
      else r.fail("consensus.refine", "expected levenberg_marquardt, nelder_mead or none, got '" + v + "'");
    }
    if (const auto m = k["detrend"]) {
      const std::string v = m.as<std::string>("");
      if (v == "linear") o.objective.detrend = ProfileDetrend::Linear;
      else if (v == "mean") o.objective.detrend = ProfileDetrend::Mean;
      else r.fail("consensus.detrend", "expected linear or mean, got '" + v + "'");
    }
    r.get(k, "consensus", "refine_max_iterations", o.refine_max_iterations);
    r.get(k, "consensus", "plausibility_weight", o.plausibility_weight);
    r.get(k, "consensus", "subtract_noise_spread", o.subtract_noise_spread);
    r.get(k, "consensus", "half_car_wheel_restart", o.half_car_wheel_restart);
    if (!(o.plausibility_weight >= 0)) r.fail("consensus.plausibility_weight", "must be >= 0");
    if (const auto n = k["plausible_ranges"]) {
      PlausibleHalfCarRanges& pr = o.plausible_ranges;
      const std::pair<const char*, PlausibleRange*> fields[] = {
          {"suspension_frequency_hz", &pr.suspension_frequency_hz},
          {"wheel_hop_frequency_hz", &pr.wheel_hop_frequency_hz},
          {"damping_ratio", &pr.damping_ratio},
          {"static_tyre_deflection_m", &pr.static_tyre_deflection_m},
          {"unsprung_mass_ratio", &pr.unsprung_mass_ratio},
          {"pitch_dynamic_index", &pr.pitch_dynamic_index}};
      std::set<std::string> names;
      for (const auto& [name, range] : fields) names.insert(name);
      r.check_keys(n, "consensus.plausible_ranges", names);
      for (const auto& [name, range] : fields) {
        const auto v = n[name];
        if (!v) continue;
        const std::string key = std::string("consensus.plausible_ranges.") + name;
        std::vector<double> mm;
        try {
          mm = v.as<std::vector<double>>();
        } catch (const YAML::Exception&) {
          r.fail(key, "expected [min, max]");
        }
        if (mm.size() != 2 || !(mm[0] >= 0) || !(mm[1] > mm[0])) r.fail(key, "expected [min, max] with 0 <= min < max");
        *range = {mm[0], mm[1]};
      }
    }
    r.get(k, "consensus", "improved_ce_generations", o.improved_ce_generations);
    r.get(k, "consensus", "improved_ce_population", o.improved_ce_population);
    r.get(k, "consensus", "cross_entropy_population", o.cross_entropy.population);
    r.get(k, "consensus", "cross_entropy_generations", o.cross_entropy.max_generations);
    r.get(k, "consensus", "seed", o.cross_entropy.seed);
  }
  return c;
}

PipelineConfig load_pipeline_config(const std::filesystem::path& path) {
  return parse_pipeline_config(load_yaml_file(path), path.string());
}

InverseOptions inverse_options(const PipelineConfig& c) {
  InverseOptions o;
  o.settle_time_s = c.settle_time_s;
  o.newmark = NewmarkConstants::with_gamma(c.newmark_gamma);
  return o;
}

double wheelbase_for(const PipelineConfig& c, const std::string& id) {
  if (const auto it = c.known_wheelbase_m.find(id); it != c.known_wheelbase_m.end()) return it->second;
  const auto it = c.wheelbase_m.find(id);
  return it == c.wheelbase_m.end() ? c.default_wheelbase_m : it->second;
}

}  // namespace roadfleet
