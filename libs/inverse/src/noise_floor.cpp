#include "roadfleet/inverse/noise_floor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "roadfleet/signal/psd.h"
#include "roadfleet/signal/statistics.h"

namespace roadfleet {
namespace {

// The noise floor N: the median density of psd over the noise band of sample rate fs
// (NaN if no bin falls in it).
double noise_band_median(const Psd& psd, double fs) {
  std::vector<double> noise;
  for (std::size_t k = 0; k < psd.frequency.size(); ++k)
    if (psd.frequency[k] >= kNoiseBandLowFraction * fs && psd.frequency[k] <= kNoiseBandHighFraction * fs)
      noise.push_back(psd.density[k]);
  return noise.empty() ? std::numeric_limits<double>::quiet_NaN() : median(noise);
}

}  // namespace

BandSnr band_snr(std::span<const double> signal, double dt_s, double f_lo_hz, double f_hi_hz) {
  if (!(dt_s > 0)) throw std::invalid_argument("band_snr: dt_s must be > 0");
  const double fs = 1.0 / dt_s;
  if (!(f_lo_hz > 0 && f_hi_hz > f_lo_hz && f_hi_hz < kNoiseBandLowFraction * fs))
    throw std::invalid_argument("band_snr: need 0 < f_lo < f_hi < " + std::to_string(kNoiseBandLowFraction * fs) + " Hz");
  if (signal.size() < 256) throw std::invalid_argument("band_snr: need >= 256 samples");
  // Segments long enough to resolve the band (>= 4 bins in it), at most a quarter of the signal.
  std::size_t seg = 256;
  while (seg < signal.size() / 4 && fs / static_cast<double>(seg) > 0.25 * (f_hi_hz - f_lo_hz)) seg *= 2;
  const Psd psd = welch_psd(signal, dt_s, seg, WelchDetrend::Linear);
  std::vector<double> band;
  for (std::size_t k = 0; k < psd.frequency.size(); ++k)
    if (psd.frequency[k] >= f_lo_hz && psd.frequency[k] <= f_hi_hz) band.push_back(psd.density[k]);
  const double noise = noise_band_median(psd, fs);
  if (std::isnan(noise) || band.empty()) throw std::invalid_argument("band_snr: the signal is too short to resolve the bands");
  BandSnr r;
  r.noise_density = noise;
  for (double d : band) r.band_density += d;
  r.band_density /= static_cast<double>(band.size());
  r.snr = r.noise_density > 0 ? r.band_density / r.noise_density - 1.0 : std::numeric_limits<double>::infinity();
  return r;
}

double noise_floor_density(std::span<const double> signal, double dt_s) {
  if (!(dt_s > 0)) throw std::invalid_argument("noise_floor_density: dt_s must be > 0");
  if (signal.size() < 256) throw std::invalid_argument("noise_floor_density: need >= 256 samples");
  return noise_band_median(welch_psd(signal, dt_s, 256, WelchDetrend::Linear), 1.0 / dt_s);
}

CleanBand clean_shortest_wavelength(std::span<const std::span<const double>> signals, double dt_s, double speed_mps,
                                    double min_band_snr) {
  if (!(dt_s > 0) || !(speed_mps > 0))
    throw std::invalid_argument("clean_shortest_wavelength: dt_s and speed_mps must be > 0");
  if (std::all_of(signals.begin(), signals.end(), [](const auto& s) { return s.empty(); }))
    throw std::invalid_argument("clean_shortest_wavelength: no signal");
  for (const double w : kShortestWavelengthCandidates_m) {
    const double f_lo = speed_mps / (1.2 * w), f_hi = speed_mps / w;
    if (!(f_hi < kNoiseBandLowFraction / dt_s)) continue;
    double lowest = std::numeric_limits<double>::infinity();
    try {
      for (const auto& s : signals)
        if (!s.empty()) lowest = std::min(lowest, band_snr(s, dt_s, f_lo, f_hi).snr);
    } catch (const std::invalid_argument&) {
      continue;  // too short to resolve this band
    }
    if (lowest >= min_band_snr) return {w, lowest, true};
  }
  return {};
}

}  // namespace roadfleet
