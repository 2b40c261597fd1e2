#include "roadfleet/pipeline/evaluation.h"

#include "roadfleet/signal/statistics.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "roadfleet/geo/road_network.h"
#include "roadfleet/pipeline/solve_outputs.h"
#include "roadfleet/roughness/iri.h"
#include "roadfleet/roughness/iri_filtered_correlation.h"
#include "roadfleet/signal/band_pass.h"

namespace roadfleet {

namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string f;
  std::istringstream ss(line);
  while (std::getline(ss, f, ',')) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

double parse_number(const std::string& s, const std::string& where) {
  try {
    std::size_t pos = 0;
    const double v = std::stod(s, &pos);
    if (pos != s.size()) throw std::invalid_argument(s);
    return v;
  } catch (const std::exception&) {
    throw std::runtime_error(where + ": expected a number, got '" + s + "'");
  }
}

}  // namespace

double iri_in_direction(std::span<const double> chainage_m, std::span<const double> elevation_m, bool reverse) {
  const std::size_t n = chainage_m.size();
  std::vector<double> d(n), e(n);
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t k = reverse ? n - 1 - j : j;
    d[j] = reverse ? chainage_m.back() - chainage_m[k] : chainage_m[k] - chainage_m.front();
    e[j] = elevation_m[k];
  }
  return iri_m_per_km(d, e);
}

double chainage_error_m(std::span<const double> front_chainage_m, std::span<const double> true_chainage_m,
                        std::size_t first_sample) {
  std::vector<double> e;
  for (std::size_t i = 0; i < front_chainage_m.size() && first_sample + i < true_chainage_m.size(); ++i)
    e.push_back(front_chainage_m[i] - true_chainage_m[first_sample + i]);
  if (e.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(e.begin(), e.begin() + static_cast<std::ptrdiff_t>(e.size() / 2), e.end());
  return e[e.size() / 2];
}

SectionEvaluation evaluate_profile(const std::string& section_id, std::span<const double> chainage_m,
                                   std::span<const double> elevation_m, const RoadProfile& truth, bool reverse) {
  SectionEvaluation e;
  e.section_id = section_id;
  if (chainage_m.size() < 2 || chainage_m.size() != elevation_m.size())
    throw std::invalid_argument("evaluate_profile: " + section_id + ": need >= 2 samples of chainage and elevation");
  e.start_m = chainage_m.front();
  e.end_m = chainage_m.back();
  const double h = (e.end_m - e.start_m) / static_cast<double>(chainage_m.size() - 1);
  std::vector<double> t(chainage_m.size());
  for (std::size_t j = 0; j < t.size(); ++j) t[j] = truth.at(chainage_m[j]);
  e.band_error = band_error(elevation_m, t, h);
  e.band_correlation = band_correlation(elevation_m, t, h);
  e.iri_estimate_m_per_km = iri_in_direction(chainage_m, elevation_m, reverse);
  e.iri_true_m_per_km = iri_in_direction(chainage_m, t, reverse);
  e.iri_error = std::abs(e.iri_estimate_m_per_km - e.iri_true_m_per_km) / e.iri_true_m_per_km;
  constexpr double kStep_m = 0.05;
  const int steps = static_cast<int>(std::lround(kMaxChainageOffset_m / kStep_m));
  std::vector<double> ts(chainage_m.size());
  for (int k = -steps; k <= steps; ++k) {
    for (std::size_t j = 0; j < ts.size(); ++j) ts[j] = truth.at(chainage_m[j] + k * kStep_m);
    const double c = band_correlation(elevation_m, ts, h);
    if (!(c <= e.shifted_band_correlation)) {
      e.shifted_band_correlation = c;
      e.chainage_offset_m = k * kStep_m;
    }
  }
  IriFilteredCorrelationOptions ifc;
  ifc.max_offset_m = kMaxChainageOffset_m;
  const IriFilteredCorrelation c = iri_filtered_correlation(chainage_m, elevation_m, truth, reverse, ifc);
  e.iri_filtered_correlation = c.rho;
  e.iri_filtered_offset_m = c.best_offset_m;
  return e;
}

EvaluationSummary summarise(std::vector<SectionEvaluation> sections) {
  EvaluationSummary s;
  std::vector<double> be, bc, ie, ifc;
  for (const auto& e : sections) {
    if (!std::isfinite(e.band_error)) {
      ++s.sections_without_profile;
      continue;
    }
    be.push_back(e.band_error);
    bc.push_back(e.band_correlation);
    ie.push_back(e.iri_error);
    ifc.push_back(e.iri_filtered_correlation);
  }
  s.sections = std::move(sections);
  if (!be.empty()) {
    s.median_band_error = median(be);
    s.worst_band_error = *std::max_element(be.begin(), be.end());
    s.median_band_correlation = median(bc);
    s.worst_band_correlation = *std::min_element(bc.begin(), bc.end());
    s.median_iri_error = median(ie);
    s.worst_iri_error = *std::max_element(ie.begin(), ie.end());
    s.median_iri_filtered_correlation = median(ifc);
    s.worst_iri_filtered_correlation = *std::min_element(ifc.begin(), ifc.end());
    s.worst_shifted_band_correlation = 1.0;
    for (const auto& e : s.sections)
      if (std::isfinite(e.band_error)) {
        s.worst_chainage_offset_m = std::max(s.worst_chainage_offset_m, std::abs(e.chainage_offset_m));
        s.worst_shifted_band_correlation = std::min(s.worst_shifted_band_correlation, e.shifted_band_correlation);
      }
  }
  return s;
}

RoadProfile read_profile_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot open");
  std::string line;
  std::size_t ln = 0;
  std::vector<double> x, y;
  bool header = false;
  while (std::getline(in, line)) {
    ++ln;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::string where = path.string() + ":" + std::to_string(ln);
    if (!header) {
      if (line.rfind("chainage_m,elevation_m", 0) != 0)
        throw std::runtime_error(where + ": header must be chainage_m,elevation_m, got '" + line + "'");
      header = true;
      continue;
    }
    const auto f = split_csv(line);
    if (f.size() < 2) throw std::runtime_error(where + ": expected chainage_m,elevation_m");
    x.push_back(parse_number(f[0], where + ": chainage_m"));
    y.push_back(parse_number(f[1], where + ": elevation_m"));
  }
  if (x.size() < 2) throw std::runtime_error(path.string() + ": fewer than 2 samples");
  RoadProfile p;
  p.start_m = x.front();
  p.spacing_m = (x.back() - x.front()) / static_cast<double>(x.size() - 1);
  if (!(p.spacing_m > 0)) throw std::runtime_error(path.string() + ": chainage must increase");
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::abs(x[i] - p.chainage_m(i)) > 1e-3 * p.spacing_m + 1e-6)
      throw std::runtime_error(path.string() + ": chainage not uniformly spaced near " + std::to_string(x[i]) + " m");
  p.elevation_m = std::move(y);
  return p;
}

EvaluationSummary evaluate_solve(const std::filesystem::path& solve_dir, const std::filesystem::path& truth_dir,
                                 bool rev_uses_fwd_truth) {
  const auto sections_csv = solve_dir / "sections.csv";
  std::ifstream in(sections_csv);
  if (!in) throw std::runtime_error(sections_csv.string() + ": cannot open");
  std::string line;
  std::size_t ln = 0;
  std::map<std::string, RoadProfile> truths;
  std::vector<SectionEvaluation> evals;
  std::vector<std::string> cols;
  // Column index by header name; npos for an optional column that is absent.
  constexpr std::size_t npos = static_cast<std::size_t>(-1);
  std::size_t c_id = npos, c_road = npos, c_dir = npos, c_start = npos, c_end = npos, c_status = npos;
  while (std::getline(in, line)) {
    ++ln;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::string where = sections_csv.string() + ":" + std::to_string(ln);
    const auto f = split_csv(line);
    if (cols.empty()) {
      cols = f;
      const auto column = [&](const char* name, bool required) {
        const auto it = std::find(cols.begin(), cols.end(), name);
        if (it == cols.end() && required)
          throw std::runtime_error(where + ": header: no column '" + name + "' (not a sections.csv header)");
        return it == cols.end() ? npos : static_cast<std::size_t>(it - cols.begin());
      };
      c_id = column("section_id", true);
      c_road = column("road_id", true);
      c_dir = column("direction", true);
      c_start = column("start_m", true);
      c_end = column("end_m", true);
      c_status = column("status", false);
      continue;
    }
    if (f.size() < cols.size())
      throw std::runtime_error(where + ": expected " + std::to_string(cols.size()) + " fields as in the header, got " +
                               std::to_string(f.size()));
    const std::string& id = f[c_id];
    const std::string& road = f[c_road];
    const std::string& dir = f[c_dir];
    const std::string status = c_status == npos ? std::string() : f[c_status];
    const auto prof_path = solve_dir / "profiles" / (section_file_stem(id) + ".csv");
    SectionEvaluation e;
    e.section_id = id;
    e.start_m = parse_number(f[c_start], where + ": start_m");
    e.end_m = parse_number(f[c_end], where + ": end_m");
    e.status = status;
    std::string truth_dir_name = dir;
    if (dir == "rev" && rev_uses_fwd_truth) truth_dir_name = "fwd";
    const auto truth_path = truth_dir / ("profile_" + road + "_" + truth_dir_name + ".csv");
    if (!std::filesystem::exists(truth_path)) continue;  // no truth for this road/direction
    if (!std::filesystem::exists(prof_path)) {
      evals.push_back(e);
      continue;
    }
    auto it = truths.find(truth_path.string());
    if (it == truths.end()) it = truths.emplace(truth_path.string(), read_profile_csv(truth_path)).first;
    const RoadProfile est = read_profile_csv(prof_path);
    const auto x = est.chainages_m();
    SectionEvaluation full = evaluate_profile(id, x, est.elevation_m, it->second, dir == "rev");
    full.status = status;
    evals.push_back(full);
  }
  return summarise(std::move(evals));
}

void write_evaluation_csv(const std::filesystem::path& path, const EvaluationSummary& summary) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
  out << "section_id,start_m,end_m,status,band_error,band_correlation,iri_estimate_m_per_km,iri_true_m_per_km,iri_error,"
         "chainage_offset_m,shifted_band_correlation,iri_filtered_correlation,iri_filtered_offset_m\n";
  out.precision(8);
  for (const auto& e : summary.sections)
    out << e.section_id << ',' << e.start_m << ',' << e.end_m << ',' << e.status << ',' << e.band_error << ','
        << e.band_correlation << ',' << e.iri_estimate_m_per_km << ',' << e.iri_true_m_per_km << ',' << e.iri_error
        << ',' << e.chainage_offset_m << ',' << e.shifted_band_correlation << ',' << e.iri_filtered_correlation << ','
        << e.iri_filtered_offset_m << '\n';
}

}  // namespace roadfleet
