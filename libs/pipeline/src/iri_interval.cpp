#include "roadfleet/pipeline/iri_interval.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>

#include "roadfleet/inverse/drift_removal.h"
#include "roadfleet/pipeline/section_alignment.h"
#include "roadfleet/pipeline/section_report.h"

namespace roadfleet {
namespace {

// FNV-1a: a stable hash of the section id (std::hash may differ between libraries).
std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

// Linear-interpolated quantile of sorted values.
double sorted_quantile(const std::vector<double>& v, double q) {
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (pos - static_cast<double>(i)) * (v[j] - v[i]);
}

}  // namespace

IriInterval combine_iri_interval(double iri, double boot_low, double boot_high, double m_low, double m_high) {
  IriInterval out;
  out.bootstrap_low_m_per_km = boot_low;
  out.bootstrap_high_m_per_km = boot_high;
  const double d_low = std::isfinite(boot_low) ? std::max(0.0, iri - boot_low) : 0.0;
  const double d_high = std::isfinite(boot_high) ? std::max(0.0, boot_high - iri) : 0.0;
  out.low_m_per_km = std::max(0.0, iri - std::hypot(d_low, m_low * iri));
  out.high_m_per_km = iri + std::hypot(d_high, m_high * iri);
  return out;
}

IriInterval iri_interval(const Section& section, const IriIntervalInput& in, const IriIntervalOptions& o) {
  if (!in.consensus) throw std::invalid_argument("iri_interval: no consensus");
  const ConsensusResult& cr = *in.consensus;
  const bool hc = cr.model == VehicleModel::half_car;
  const std::size_t P = in.pass_vehicle.size();
  const auto G = static_cast<std::size_t>(cr.profiles.rows());
  if (P == 0) throw std::invalid_argument("iri_interval: no passes");
  if (static_cast<std::size_t>(cr.profiles.cols()) != P * (hc ? 2 : 1))
    throw std::invalid_argument("iri_interval: pass_vehicle has " + std::to_string(P) + " passes, profiles " +
                                std::to_string(cr.profiles.cols()) + " columns");
  if (in.pass_datum_offset_m.size() != P) throw std::invalid_argument("iri_interval: pass_datum_offset_m size");
  if (cr.grid_m.empty() || G < 2) throw std::invalid_argument("iri_interval: empty grid");
  if (!(o.level > 0 && o.level < 1)) throw std::invalid_argument("iri_interval: level must be in (0, 1)");
  const std::size_t V = *std::max_element(in.pass_vehicle.begin(), in.pass_vehicle.end()) + 1;
  std::vector<std::vector<std::size_t>> passes_of(V);
  for (std::size_t p = 0; p < P; ++p) passes_of[in.pass_vehicle[p]].push_back(p);
  std::erase_if(passes_of, [](const auto& v) { return v.empty(); });

  const double h = in.grid_spacing_m, grid_lo = cr.grid_m.front();
  const double grid_hi = grid_lo + h * static_cast<double>(G - 1);
  const bool forward = section.direction == TravelDirection::forward;
  const double lo0 = in.report_start_m, hi0 = in.report_end_m;
  const std::size_t n = static_cast<std::size_t>(std::floor((hi0 - lo0) / h + 1e-9)) + 1;
  // IRI of a profile on the grid over the reported stretch moved by `shift` (kept on the
  // grid), in the direction of travel, as section_report.h computes it.
  std::vector<double> dist(n), elev(n);
  const auto iri_of = [&](const std::vector<double>& profile, double shift) {
    shift = std::clamp(shift, grid_lo - lo0, grid_hi - hi0);
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t k = forward ? j : n - 1 - j;
      const double x = std::min(lo0 + static_cast<double>(k) * h, hi0);
      dist[j] = forward ? x - lo0 : hi0 - x;
      elev[j] = interpolate_on_grid(profile, grid_lo, h, x + shift);
    }
    for (double e : elev)
      if (!std::isfinite(e)) return std::numeric_limits<double>::quiet_NaN();
    return iri_m_per_km(dist, elev, in.iri);
  };

  // Drift removal is linear on a fixed stretch, so a replicate's drift-removed mean is the
  // weighted mean of the passes' drift-removed profiles, each taken over the stretch where
  // every pass has support (as the reported profile's mean is, section_report.h): the
  // drift is removed once per pass, not once per replicate.
  std::size_t first = 0, last = G;
  for (Eigen::Index col = 0; col < cr.profiles.cols(); ++col)
    for (std::size_t g = 0; g < G; ++g)
      if (!std::isfinite(cr.profiles(static_cast<Eigen::Index>(g), col))) {
        if (g < G / 2) first = std::max(first, g + 1);
        else last = std::min(last, g);
      }
  std::vector<std::vector<double>> pass_profiles(P);
  for (std::size_t p = 0; p < P; ++p) {
    pass_profiles[p] = pass_profile(cr.profiles, p, hc);
    for (std::size_t g = 0; g < G; ++g)
      if (g < first || g >= last) pass_profiles[p][g] = NAN;
  }
  const std::vector<std::vector<double>> drift_removed =
      remove_drift_each(pass_profiles, h, in.drift_cutoff_wavelength_m);

  // A replicate's value depends only on its pass weights, and with few vehicles most draws
  // repeat an earlier one (3 vehicles: 10 distinct draws of 3; 5: 126): each distinct draw
  // is computed once.
  std::mt19937_64 rng(fnv1a(section.section_id) ^ (o.seed * 0x9E3779B97F4A7C15ull));
  std::uniform_int_distribution<std::size_t> pick(0, passes_of.size() - 1);
  std::vector<std::size_t> weight(P);
  std::map<std::vector<std::size_t>, double> value_of_draw;
  std::vector<double> mean(G);
  std::vector<double> replicates;
  replicates.reserve(o.replicates);
  for (std::size_t b = 0; b < o.replicates; ++b) {
    std::fill(weight.begin(), weight.end(), 0);
    for (std::size_t k = 0; k < passes_of.size(); ++k)
      for (std::size_t p : passes_of[pick(rng)]) ++weight[p];
    const auto [it, fresh] = value_of_draw.try_emplace(weight, 0.0);
    if (fresh) {
      // The weighted mean of the drawn passes' profiles and their mean datum.
      std::fill(mean.begin(), mean.end(), 0.0);
      double datum = 0, drawn = 0;
      for (std::size_t p = 0; p < P; ++p) {
        if (!weight[p]) continue;
        const double wp = static_cast<double>(weight[p]);
        for (std::size_t g = 0; g < G; ++g) mean[g] += wp * drift_removed[p][g];
        datum += wp * in.pass_datum_offset_m[p];
        drawn += wp;
      }
      for (double& m : mean) m /= drawn;
      it->second = iri_of(mean, datum / drawn);
    }
    if (std::isfinite(it->second)) replicates.push_back(it->second);
  }
  IriInterval out;
  if (replicates.size() >= 2) {
    std::sort(replicates.begin(), replicates.end());
    out = combine_iri_interval(in.iri_m_per_km, sorted_quantile(replicates, 0.5 * (1 - o.level)),
                               sorted_quantile(replicates, 0.5 * (1 + o.level)), o.model_error_low,
                               o.model_error_high);
  } else {
    out = combine_iri_interval(in.iri_m_per_km, NAN, NAN, o.model_error_low, o.model_error_high);
  }
  out.replicates = replicates.size();
  return out;
}

}  // namespace roadfleet
