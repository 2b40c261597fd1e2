#include "roadfleet/inverse/band_limit.h"

#include <stdexcept>

#include "roadfleet/signal/butterworth.h"

namespace roadfleet {

double band_limit_cutoff_hz(double max_speed_mps, double shortest_wavelength_m) {
  if (!(max_speed_mps > 0) || !(shortest_wavelength_m > 0))
    throw std::invalid_argument("band_limit_cutoff_hz: speed and wavelength must be > 0");
  return max_speed_mps / shortest_wavelength_m;
}

std::vector<double> band_limit(std::span<const double> signal, double dt_s, double cutoff_hz, int order) {
  const double fs = 1.0 / dt_s;
  if (!(cutoff_hz > 0) || cutoff_hz >= 0.45 * fs) return {signal.begin(), signal.end()};
  return filtfilt(butterworth_lowpass(order, cutoff_hz, fs), signal);
}

}  // namespace roadfleet
