#include "roadfleet/inverse/drift_removal.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "roadfleet/signal/butterworth.h"
#include "roadfleet/signal/detrend.h"

namespace roadfleet {

std::vector<double> remove_drift(std::span<const double> profile_m, double spacing_m, double cutoff_wavelength_m) {
  if (!(spacing_m > 0) || !(cutoff_wavelength_m > 4 * spacing_m))
    throw std::invalid_argument("remove_drift: need spacing > 0 and a cut-off wavelength of more than 4 samples");
  // Work on the finite run between leading and trailing NaN (no support / settling).
  std::size_t first = 0, last = profile_m.size();
  while (first < last && !std::isfinite(profile_m[first])) ++first;
  while (last > first && !std::isfinite(profile_m[last - 1])) --last;
  std::vector<double> out(profile_m.size(), NAN);
  if (last - first < 8) return out;
  const auto run = profile_m.subspan(first, last - first);
  for (double v : run)
    if (!std::isfinite(v)) throw std::invalid_argument("remove_drift: NaN inside the profile");
  const std::vector<double> filtered =
      filtfilt(butterworth_highpass(4, 1.0 / cutoff_wavelength_m, 1.0 / spacing_m), detrend_polynomial(run, 2));
  std::copy(filtered.begin(), filtered.end(), out.begin() + static_cast<std::ptrdiff_t>(first));
  return out;
}

}  // namespace roadfleet
