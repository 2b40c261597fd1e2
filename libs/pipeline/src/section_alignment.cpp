#include "roadfleet/pipeline/section_alignment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <utility>

#include "roadfleet/pipeline/alignment.h"
#include "roadfleet/signal/statistics.h"

namespace roadfleet {

double interpolate_on_grid(const std::vector<double>& y, double grid_start_m, double spacing_m, double x) {
  const double u = (x - grid_start_m) / spacing_m;
  if (y.size() < 2 || !(u >= -1e-9) || u > static_cast<double>(y.size() - 1) + 1e-9) return NAN;
  const std::size_t j = std::min(static_cast<std::size_t>(std::max(0.0, std::floor(u))), y.size() - 2);
  const double w = u - static_cast<double>(j);
  return (1 - w) * y[j] + w * y[j + 1];
}

std::vector<double> shifted_profile(const std::vector<double>& in, double spacing_m, double offset_m) {
  std::vector<double> out(in.size());
  for (std::size_t j = 0; j < in.size(); ++j)
    out[j] = interpolate_on_grid(in, 0.0, spacing_m, static_cast<double>(j) * spacing_m + offset_m);
  return out;
}

namespace {

// Each profile moved by its offset (shifted_profile).
std::vector<std::vector<double>> shifted_profiles(const std::vector<std::vector<double>>& profiles,
                                                  const std::vector<double>& offsets, double h) {
  std::vector<std::vector<double>> out(profiles.size());
  for (std::size_t p = 0; p < profiles.size(); ++p) out[p] = shifted_profile(profiles[p], h, offsets[p]);
  return out;
}

// The fleet's datum (header, step 3): the mean of the offsets within kOutlierOffset_m of
// their median. `offsets` not empty.
double fleet_datum(const std::vector<double>& offsets) {
  const double median_offset = median(offsets);
  std::vector<double> inliers;
  for (double v : offsets)
    if (std::abs(v - median_offset) <= kOutlierOffset_m) inliers.push_back(v);
  return mean(inliers);
}

// Mean of the shifted profiles but `skip` where any covers the grid point (NaN elsewhere).
std::vector<double> mean_of_shifted(const std::vector<std::vector<double>>& shifted, std::size_t size,
                                    std::size_t skip = static_cast<std::size_t>(-1)) {
  std::vector<double> sum(size, 0.0);
  std::vector<int> count(size, 0);
  for (std::size_t p = 0; p < shifted.size(); ++p) {
    if (p == skip) continue;
    const auto& s = shifted[p];
    for (std::size_t j = 0; j < s.size() && j < size; ++j)
      if (std::isfinite(s[j])) {
        sum[j] += s[j];
        ++count[j];
      }
  }
  for (std::size_t j = 0; j < size; ++j) sum[j] = count[j] ? sum[j] / count[j] : NAN;
  return sum;
}

// Mean of the aligned profiles where any covers the grid point (NaN elsewhere).
std::vector<double> mean_aligned(const std::vector<std::vector<double>>& profiles, const std::vector<double>& offsets,
                                 double h, std::size_t size) {
  return mean_of_shifted(shifted_profiles(profiles, offsets, h), size);
}

// Pass p's profile band-passed, cut to the length it is correlated at with the reference.
BandPassedProfile band_passed_for_pair(const std::vector<double>& profile, std::size_t n, double h,
                                       const AlignmentOptions& o) {
  return band_passed_profile(std::span(profile).first(n), h, o.min_wavelength_m, o.max_wavelength_m);
}

// align_section with each pass's band-passed run at its pair length (moving[p], as
// band_passed_for_pair) given.
SectionAlignment align_section_band_passed(const std::vector<std::vector<double>>& profiles, double h,
                                           std::size_t reference_index, const AlignmentOptions& o,
                                           std::vector<BandPassedProfile> moving, const GridStretch& must_cover) {
  const std::size_t P = profiles.size();
  SectionAlignment out;
  out.reference_pass = reference_index;
  out.passes.resize(P);
  out.residual_m.resize(P);
  if (P == 0) return out;
  std::vector<double> offsets(P, 0.0);
  std::vector<AlignmentResult> ar(P);
  std::vector<double> reference = profiles[reference_index];
  // Each pass is band-passed once for all rounds and the reference once per round (per
  // length, when passes differ in length): the correlations are those of align_profiles
  // on the raw profiles, which band-passes both of each pair, cut to the shorter.
  const auto band_passed = [&](const std::vector<double>& profile, std::size_t n) {
    return band_passed_for_pair(profile, n, h, o);
  };
  const auto pair_size = [&](std::size_t p) { return std::min(profiles[p].size(), reference.size()); };
  for (int round = 0; round < std::max(1, o.iterations); ++round) {
    std::map<std::size_t, BandPassedProfile> fixed;  // by pair size
    if (round == 0) fixed.emplace(pair_size(reference_index), moving[reference_index]);  // the reference pass itself
    for (std::size_t p = 0; p < P; ++p) {
      auto [it, fresh] = fixed.try_emplace(pair_size(p));
      if (fresh) it->second = band_passed(reference, pair_size(p));
      ar[p] = align_band_passed(it->second, moving[p], h, o.max_lag_m, o.max_wavelength_m);
      offsets[p] = ar[p].valid ? ar[p].offset_m : 0.0;
    }
    reference = mean_aligned(profiles, offsets, h, reference.size());
  }

  // Far offsets (header, step 2b).
  if (o.far_max_lag_m > o.max_lag_m) {
    std::vector<double> correlations;
    for (const AlignmentResult& a : ar)
      if (a.valid) correlations.push_back(a.correlation);
    if (correlations.size() >= 3) {
      const double median_correlation = median(correlations);
      std::vector<std::vector<double>> shifted = shifted_profiles(profiles, offsets, h);  // at offsets, kept current
      bool moved = false;
      for (std::size_t p = 0; p < P; ++p) {
        if (ar[p].valid && ar[p].correlation >= median_correlation) continue;
        // Against the others only: the mean holds the pass itself at its false offset.
        const AlignmentResult far =
            align_band_passed(band_passed(mean_of_shifted(shifted, reference.size(), p), pair_size(p)), moving[p], h,
                              o.far_max_lag_m, o.max_wavelength_m);
        if (!far.valid || far.correlation < median_correlation || std::abs(far.offset_m - offsets[p]) < h) continue;
        // Moved by the offset, the pass covers [first h - offset, last h - offset].
        const auto finite = [](double v) { return std::isfinite(v); };
        const auto first = std::find_if(profiles[p].begin(), profiles[p].end(), finite);
        const auto last = std::find_if(profiles[p].rbegin(), profiles[p].rend(), finite);
        if (first == profiles[p].end()) continue;
        const double lo = h * static_cast<double>(first - profiles[p].begin()) - far.offset_m;
        const double hi = h * static_cast<double>(profiles[p].rend() - last - 1) - far.offset_m;
        if (lo > must_cover.lo_m || hi < must_cover.hi_m) continue;
        ar[p] = far;
        offsets[p] = far.offset_m;
        shifted[p] = shifted_profile(profiles[p], h, offsets[p]);
        moved = true;
      }
      if (moved) reference = mean_of_shifted(shifted, reference.size());
    }
  }

  // False peaks (header, step 2).
  std::vector<double> valid_offsets, correlations;
  for (std::size_t p = 0; p < P; ++p)
    if (ar[p].valid) valid_offsets.push_back(offsets[p]), correlations.push_back(ar[p].correlation);
  if (valid_offsets.size() >= 3) {
    const double median_offset = median(valid_offsets), median_correlation = median(correlations);
    const double limit = std::max(kOutlierOffset_m, 4.0 * robust_sigma(valid_offsets));
    for (std::size_t p = 0; p < P; ++p) {
      if (!ar[p].valid || std::abs(offsets[p] - median_offset) <= limit || ar[p].correlation >= median_correlation)
        continue;
      AlignmentResult again = align_profiles(reference, shifted_profile(profiles[p], h, median_offset), h,
                                             kOutlierOffset_m, o.min_wavelength_m, o.max_wavelength_m);
      if (!again.valid) continue;
      again.offset_m += median_offset;
      ar[p] = again;
      offsets[p] = again.offset_m;
    }
  }

  // Datum (header, step 3).
  valid_offsets.clear();
  for (std::size_t p = 0; p < P; ++p)
    if (ar[p].valid) valid_offsets.push_back(offsets[p]);
  if (!valid_offsets.empty()) out.datum_offset_m = fleet_datum(valid_offsets);

  // Residuals (step 4) in the aligned frame; offsets relative to the datum.
  ReferenceWindows reference_windows;  // the reference's windows band-passed once for all passes
  for (std::size_t p = 0; p < P; ++p) {
    out.residual_m[p] =
        align_profiles_windowed(reference, shifted_profile(profiles[p], h, offsets[p]), h, o.windowed, reference_windows);
    out.passes[p].offset_m = ar[p].valid ? offsets[p] - out.datum_offset_m : offsets[p];
    out.passes[p].correlation = ar[p].correlation;
    out.passes[p].valid = ar[p].valid;
  }
  return out;
}

SectionAlignment align_one_band(const std::vector<std::vector<double>>& profiles, double h, std::size_t reference_index,
                                const AlignmentOptions& o, const GridStretch& must_cover) {
  std::vector<BandPassedProfile> moving(profiles.size());
  if (reference_index < profiles.size())
    for (std::size_t p = 0; p < profiles.size(); ++p)
      moving[p] = band_passed_for_pair(profiles[p], std::min(profiles[p].size(), profiles[reference_index].size()), h, o);
  return align_section_band_passed(profiles, h, reference_index, o, std::move(moving), must_cover);
}

}  // namespace

std::vector<std::size_t> reference_candidates(std::span<const std::size_t> samples,
                                              std::span<const std::size_t> vehicle,
                                              std::span<const std::string> pass_id, std::size_t count) {
  std::vector<std::size_t> order(samples.size());
  for (std::size_t p = 0; p < order.size(); ++p) order[p] = p;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return samples[a] != samples[b] ? samples[a] > samples[b] : pass_id[a] < pass_id[b];
  });
  std::vector<std::size_t> out;
  std::set<std::size_t> vehicles;
  for (std::size_t p : order)
    if (out.size() < count && vehicles.insert(vehicle[p]).second) out.push_back(p);
  return out;
}

namespace {

SectionAlignment align_one_band(const std::vector<std::vector<double>>& profiles, double h,
                                std::span<const std::size_t> candidates, const AlignmentOptions& o,
                                const GridStretch& must_cover) {
  if (candidates.size() < 2)
    return align_one_band(profiles, h, candidates.empty() ? 0 : candidates.front(), o, must_cover);
  // Each profile band-passed once, for the choice and the alignment after it: with one
  // size (a section's grid) align_profiles of two profiles is align_band_passed of their
  // band-passed runs, and every pair length is that size.
  const bool one_size = std::all_of(profiles.begin(), profiles.end(),
                                    [&](const std::vector<double>& x) { return x.size() == profiles.front().size(); });
  std::vector<BandPassedProfile> band_passed(one_size ? profiles.size() : 0);
  for (std::size_t p = 0; p < band_passed.size(); ++p)
    band_passed[p] = band_passed_for_pair(profiles[p], profiles[p].size(), h, o);
  std::size_t best = candidates.front();
  std::pair<double, double> best_score{-1.0, -1.0};  // median, mean
  for (std::size_t c : candidates) {
    std::vector<double> correlations;
    for (std::size_t p = 0; p < profiles.size(); ++p) {
      if (p == c) continue;
      const AlignmentResult a =
          one_size ? align_band_passed(band_passed[c], band_passed[p], h, o.max_lag_m, o.max_wavelength_m)
                   : align_profiles(profiles[c], profiles[p], h, o.max_lag_m, o.min_wavelength_m, o.max_wavelength_m);
      correlations.push_back(a.valid ? a.correlation : 0.0);
    }
    if (correlations.empty()) continue;
    const std::pair<double, double> score{median(correlations), mean(correlations)};
    if (score > best_score) best_score = score, best = c;
  }
  return one_size ? align_section_band_passed(profiles, h, best, o, std::move(band_passed), must_cover)
                  : align_one_band(profiles, h, best, o, must_cover);
}

// The coarse band's registration, then the fine band's within +-fine_max_lag_m of it
// (header). `align(profiles, options, must_cover)` is one band's.
template <class AlignOneBand>
SectionAlignment align_coarse_then_fine(const std::vector<std::vector<double>>& profiles, double h,
                                        const AlignmentOptions& o, const GridStretch& must_cover,
                                        const AlignOneBand& align) {
  if (!(o.coarse_min_wavelength_m > 0)) return align(profiles, o, must_cover);
  // The coarse band ends where every pass still overlaps the others by two of its longest
  // wavelengths at the largest lag (align_band_passed's minimum overlap); narrower than an
  // octave, the one band alone.
  double shortest_run_m = std::numeric_limits<double>::infinity();
  for (const std::vector<double>& x : profiles)
    shortest_run_m = std::min(shortest_run_m, h * static_cast<double>(std::count_if(x.begin(), x.end(), [](double v) {
                                                return std::isfinite(v);
                                              })));
  const double coarse_max_m =
      std::min(o.coarse_max_wavelength_m, (shortest_run_m - std::max(o.max_lag_m, o.far_max_lag_m)) / 2.2);
  if (!(coarse_max_m >= 2 * o.coarse_min_wavelength_m)) return align(profiles, o, must_cover);
  AlignmentOptions coarse = o;
  coarse.min_wavelength_m = o.coarse_min_wavelength_m;
  coarse.max_wavelength_m = coarse_max_m;
  coarse.windowed.window_m = 0;
  const SectionAlignment c = align(profiles, coarse, must_cover);
  const std::size_t P = profiles.size();
  std::vector<double> coarse_m(P, 0.0);
  std::vector<std::vector<double>> moved(P);
  for (std::size_t p = 0; p < P; ++p) {
    if (c.passes[p].valid) coarse_m[p] = c.passes[p].offset_m + c.datum_offset_m;
    moved[p] = shifted_profile(profiles[p], h, coarse_m[p]);
  }
  AlignmentOptions fine = o;
  fine.max_lag_m = o.fine_max_lag_m;
  fine.far_max_lag_m = 0;
  SectionAlignment out = align(moved, fine, {});
  out.reference_pass = c.reference_pass;
  // Each pass's raw offset is the sum of the two; the datum (step 3) is taken again on it.
  std::vector<double> raw, valid_raw;
  for (std::size_t p = 0; p < P; ++p) {
    PassAlignment& a = out.passes[p];
    raw.push_back(coarse_m[p] + a.offset_m + (a.valid ? out.datum_offset_m : 0.0));
    if (a.valid) valid_raw.push_back(raw.back());
  }
  out.datum_offset_m = valid_raw.empty() ? 0.0 : fleet_datum(valid_raw);
  for (std::size_t p = 0; p < P; ++p)
    out.passes[p].offset_m = out.passes[p].valid ? raw[p] - out.datum_offset_m : 0.0;
  return out;
}

}  // namespace

SectionAlignment align_section(const std::vector<std::vector<double>>& profiles, double h, std::size_t reference_index,
                               const AlignmentOptions& o, const GridStretch& must_cover) {
  return align_coarse_then_fine(profiles, h, o, must_cover,
                                [&](const std::vector<std::vector<double>>& x, const AlignmentOptions& b,
                                    const GridStretch& cover) { return align_one_band(x, h, reference_index, b, cover); });
}

SectionAlignment align_section(const std::vector<std::vector<double>>& profiles, double h,
                               std::span<const std::size_t> candidates, const AlignmentOptions& o,
                               const GridStretch& must_cover) {
  return align_coarse_then_fine(profiles, h, o, must_cover,
                                [&](const std::vector<std::vector<double>>& x, const AlignmentOptions& b,
                                    const GridStretch& cover) { return align_one_band(x, h, candidates, b, cover); });
}

void apply_section_alignment(const SectionAlignment& a, double grid_start_m, double h,
                             std::vector<FleetPassInput>& passes) {
  for (std::size_t p = 0; p < passes.size() && p < a.passes.size(); ++p) {
    const PassAlignment& pa = a.passes[p];
    const double raw_offset = pa.valid ? pa.offset_m + a.datum_offset_m : pa.offset_m;
    const std::vector<double>& residual = a.residual_m[p];
    for (double& c : passes[p].front_chainage_m) {
      const double x = c - raw_offset;
      const auto j = static_cast<std::ptrdiff_t>(std::lround((x - grid_start_m) / h));
      const double rj =
          residual.empty() ? 0.0
                           : residual[std::clamp<std::ptrdiff_t>(j, 0, static_cast<std::ptrdiff_t>(residual.size()) - 1)];
      c = x - rj + (pa.valid ? a.datum_offset_m : 0.0);
    }
  }
}

}  // namespace roadfleet
