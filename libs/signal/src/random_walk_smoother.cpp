#include "roadfleet/signal/random_walk_smoother.h"

#include <stdexcept>

namespace roadfleet {

std::vector<double> smooth_random_walk(std::span<const double> y, std::span<const double> step_variance,
                                       double measurement_variance) {
  const std::size_t n = y.size();
  if (n == 0) throw std::invalid_argument("smooth_random_walk: no measurement");
  if (step_variance.size() != n) throw std::invalid_argument("smooth_random_walk: step_variance must have y's size");
  if (!(measurement_variance >= 0)) throw std::invalid_argument("smooth_random_walk: measurement_variance must be >= 0");
  for (std::size_t k = 1; k < n; ++k)
    if (!(step_variance[k] >= 0)) throw std::invalid_argument("smooth_random_walk: step_variance must be >= 0");

  // Forward Kalman filter. The diffuse prior's posterior after y_0 is (y_0, r).
  std::vector<double> x_filt(n), p_filt(n), p_pred(n);
  const double r = measurement_variance;
  x_filt[0] = y[0];
  p_filt[0] = p_pred[0] = r;
  for (std::size_t k = 1; k < n; ++k) {
    p_pred[k] = p_filt[k - 1] + step_variance[k];
    const double s = p_pred[k] + r;
    const double gain = s > 0 ? p_pred[k] / s : 1.0;
    x_filt[k] = x_filt[k - 1] + gain * (y[k] - x_filt[k - 1]);
    p_filt[k] = (1.0 - gain) * p_pred[k];
  }
  // Backward pass: x_s[k] = x_f[k] + C_k (x_s[k+1] - x_f[k]), C_k = P_f[k] / P_pred[k+1].
  std::vector<double> x = x_filt;
  for (std::size_t k = n - 1; k-- > 0;) {
    const double c = p_pred[k + 1] > 0 ? p_filt[k] / p_pred[k + 1] : 1.0;
    x[k] = x_filt[k] + c * (x[k + 1] - x_filt[k]);
  }
  return x;
}

}  // namespace roadfleet
