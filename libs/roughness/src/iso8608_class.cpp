#include "roadfleet/roughness/iso8608_class.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "roadfleet/signal/psd.h"

namespace roadfleet {

Iso8608Estimate estimate_iso8608_class(std::span<const double> z, double spacing_m, const Iso8608FitOptions& o) {
  if (!(spacing_m > 0))
    throw std::invalid_argument("estimate_iso8608_class: spacing_m must be > 0, got " + std::to_string(spacing_m));
  if (z.size() < 16)
    throw std::invalid_argument("estimate_iso8608_class: need at least 16 samples, got " + std::to_string(z.size()));
  const std::size_t nseg =
      o.segment_length_m > 0
          ? std::clamp<std::size_t>(static_cast<std::size_t>(std::lround(o.segment_length_m / spacing_m)), 16, z.size())
          : std::max<std::size_t>(16, z.size() / 4);
  const Psd psd = welch_psd(z, spacing_m, nseg, WelchDetrend::Linear);
  const double df = psd.frequency_resolution();
  Iso8608Estimate e;
  e.min_frequency_cycles_per_m = std::max(o.min_frequency_cycles_per_m, 2 * df);
  e.max_frequency_cycles_per_m = std::min(o.max_frequency_cycles_per_m, 0.25 / spacing_m);
  double sw = 0, swl = 0;
  for (std::size_t k = 1; k < psd.frequency.size(); ++k) {
    const double n = psd.frequency[k];
    if (n < e.min_frequency_cycles_per_m || n > e.max_frequency_cycles_per_m || !(psd.density[k] > 0)) continue;
    const double w = df / n;
    sw += w;
    swl += w * (std::log(psd.density[k]) + o.waviness * std::log(n / kIso8608N0_cycles_per_m));
    ++e.bins;
  }
  if (e.bins == 0)
    throw std::invalid_argument("estimate_iso8608_class: no PSD bin in the band [" +
                                std::to_string(e.min_frequency_cycles_per_m) + ", " +
                                std::to_string(e.max_frequency_cycles_per_m) + "] cycles/m (resolution " +
                                std::to_string(df) + " cycles/m)");
  const double ln_gd = swl / sw;
  double sr = 0;
  for (std::size_t k = 1; k < psd.frequency.size(); ++k) {
    const double n = psd.frequency[k];
    if (n < e.min_frequency_cycles_per_m || n > e.max_frequency_cycles_per_m || !(psd.density[k] > 0)) continue;
    const double r = std::log(psd.density[k]) + o.waviness * std::log(n / kIso8608N0_cycles_per_m) - ln_gd;
    sr += (df / n) * r * r;
  }
  e.rms_log_residual = std::sqrt(sr / sw);
  e.gd_n0_m3 = std::exp(ln_gd);
  e.iso_class = iso8608_class_from_gd(e.gd_n0_m3);
  return e;
}

Iso8608Estimate estimate_iso8608_class(const RoadProfile& p, const Iso8608FitOptions& o) {
  return estimate_iso8608_class(p.elevation_m, p.spacing_m, o);
}

}  // namespace roadfleet
