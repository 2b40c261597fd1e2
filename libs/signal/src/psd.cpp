#include "roadfleet/signal/psd.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>

#include "fft_plans.h"

namespace roadfleet {

namespace {

void detrend_segment(std::vector<double>& s, WelchDetrend mode) {
  const std::size_t n = s.size();
  if (mode == WelchDetrend::None || n == 0) return;
  double mean = 0;
  for (double v : s) mean += v;
  mean /= static_cast<double>(n);
  if (mode == WelchDetrend::Mean) {
    for (double& v : s) v -= mean;
    return;
  }
  // Least-squares line over the centred index t = i - (n-1)/2 (t and 1 are orthogonal).
  const double c = 0.5 * static_cast<double>(n - 1);
  double stt = 0, sty = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) - c;
    stt += t * t;
    sty += t * s[i];
  }
  const double slope = stt > 0 ? sty / stt : 0.0;
  for (std::size_t i = 0; i < n; ++i) s[i] -= mean + slope * (static_cast<double>(i) - c);
}

}  // namespace

Psd welch_psd(std::span<const double> x, double spacing, std::size_t segment_length, WelchDetrend detrend) {
  if (!(spacing > 0) || !std::isfinite(spacing))
    throw std::invalid_argument("welch_psd: spacing must be > 0, got " + std::to_string(spacing));
  const std::size_t nseg = std::min(segment_length, x.size());
  if (nseg < 4)
    throw std::invalid_argument("welch_psd: need at least 4 samples per segment, got " + std::to_string(nseg) +
                                " (signal has " + std::to_string(x.size()) + ")");
  const std::size_t hop = std::max<std::size_t>(1, nseg / 2);

  // Periodic Hann window (the DFT-even form, as in scipy.signal.get_window('hann')).
  std::vector<double> w(nseg);
  double w2 = 0;
  for (std::size_t i = 0; i < nseg; ++i) {
    w[i] = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(nseg));
    w2 += w[i] * w[i];
  }

  const std::size_t nfreq = nseg / 2 + 1;
  Psd out;
  out.segment_length = nseg;
  out.frequency.resize(nfreq);
  out.density.assign(nfreq, 0.0);
  const double fs = 1.0 / spacing;
  for (std::size_t k = 0; k < nfreq; ++k) out.frequency[k] = static_cast<double>(k) * fs / static_cast<double>(nseg);

  fft::Plan& transform = fft::plan_for(fft::Transform::real_to_complex, nseg);
  std::vector<double> seg(nseg);
  for (std::size_t start = 0; start + nseg <= x.size(); start += hop) {
    std::copy(x.begin() + static_cast<std::ptrdiff_t>(start),
              x.begin() + static_cast<std::ptrdiff_t>(start + nseg), seg.begin());
    detrend_segment(seg, detrend);
    for (std::size_t i = 0; i < nseg; ++i) transform.real[i] = seg[i] * w[i];
    transform.execute();
    for (std::size_t k = 0; k < nfreq; ++k) out.density[k] += std::norm(transform.spectrum[k]);
    ++out.segment_count;
  }
  const double scale = 1.0 / (fs * w2 * static_cast<double>(out.segment_count));
  for (std::size_t k = 0; k < nfreq; ++k) {
    const bool single = k == 0 || (nseg % 2 == 0 && k == nseg / 2);
    out.density[k] *= (single ? 1.0 : 2.0) * scale;
  }
  return out;
}

double band_power(const Psd& psd, double f_lo, double f_hi) {
  const double df = psd.frequency_resolution();
  double sum = 0;
  for (std::size_t k = 0; k < psd.frequency.size(); ++k)
    if (psd.frequency[k] >= f_lo && psd.frequency[k] <= f_hi) sum += psd.density[k];
  return sum * df;
}

}  // namespace roadfleet
