#include "roadfleet/inverse/drift_removal.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "roadfleet/signal/butterworth.h"
#include "roadfleet/signal/detrend.h"

namespace roadfleet {

namespace {

void check_drift_options(double spacing_m, double cutoff_wavelength_m) {
  if (!(spacing_m > 0) || !(cutoff_wavelength_m > 4 * spacing_m))
    throw std::invalid_argument("remove_drift: need spacing > 0 and a cut-off wavelength of more than 4 samples");
}

// The finite run [first, last) between leading and trailing NaN (no support / settling);
// first == last when it is too short to filter (fewer than 8 samples).
std::pair<std::size_t, std::size_t> finite_run(std::span<const double> profile_m) {
  std::size_t first = 0, last = profile_m.size();
  while (first < last && !std::isfinite(profile_m[first])) ++first;
  while (last > first && !std::isfinite(profile_m[last - 1])) --last;
  if (last - first < 8) return {0, 0};
  for (double v : profile_m.subspan(first, last - first))
    if (!std::isfinite(v)) throw std::invalid_argument("remove_drift: NaN inside the profile");
  return {first, last};
}

std::vector<Biquad> drift_high_pass(double spacing_m, double cutoff_wavelength_m) {
  return butterworth_highpass(4, 1.0 / cutoff_wavelength_m, 1.0 / spacing_m);
}

std::vector<double> placed(std::span<const double> run, std::size_t first, std::size_t size) {
  std::vector<double> out(size, NAN);
  std::copy(run.begin(), run.end(), out.begin() + static_cast<std::ptrdiff_t>(first));
  return out;
}

}  // namespace

std::vector<double> remove_drift(std::span<const double> profile_m, double spacing_m, double cutoff_wavelength_m) {
  check_drift_options(spacing_m, cutoff_wavelength_m);
  const auto [first, last] = finite_run(profile_m);
  if (first == last) return std::vector<double>(profile_m.size(), NAN);
  const std::vector<double> filtered = filtfilt(drift_high_pass(spacing_m, cutoff_wavelength_m),
                                                detrend_polynomial(profile_m.subspan(first, last - first), 2));
  return placed(filtered, first, profile_m.size());
}

std::vector<std::vector<double>> remove_drift_each(std::span<const std::vector<double>> profiles_m, double spacing_m,
                                                   double cutoff_wavelength_m) {
  check_drift_options(spacing_m, cutoff_wavelength_m);
  std::vector<std::pair<std::size_t, std::size_t>> runs;
  std::vector<std::vector<double>> detrended;
  for (const auto& p : profiles_m) {
    runs.push_back(finite_run(p));
    const auto [first, last] = runs.back();
    detrended.push_back(detrend_polynomial(std::span(p).subspan(first, last - first), 2));
  }
  const std::vector<std::vector<double>> filtered =
      filtfilt_each(drift_high_pass(spacing_m, cutoff_wavelength_m), detrended);
  std::vector<std::vector<double>> out;
  out.reserve(profiles_m.size());
  for (std::size_t k = 0; k < profiles_m.size(); ++k)
    out.push_back(runs[k].first == runs[k].second ? std::vector<double>(profiles_m[k].size(), NAN)
                                                  : placed(filtered[k], runs[k].first, profiles_m[k].size()));
  return out;
}

}  // namespace roadfleet
