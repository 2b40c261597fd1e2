#include "roadfleet/signal/detrend.h"

#include <Eigen/Dense>
#include <stdexcept>

namespace roadfleet {

std::vector<double> detrend_polynomial(std::span<const double> x, int degree) {
  if (degree < 0) throw std::invalid_argument("detrend_polynomial: degree must be >= 0");
  const Eigen::Index n = static_cast<Eigen::Index>(x.size());
  std::vector<double> out(x.begin(), x.end());
  if (n <= degree) return out;
  // Legendre-like scaling of the abscissa to [-1, 1] keeps the normal equations well posed.
  Eigen::MatrixXd V(n, degree + 1);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double s = n > 1 ? 2.0 * static_cast<double>(i) / static_cast<double>(n - 1) - 1.0 : 0.0;
    double p = 1.0;
    for (int d = 0; d <= degree; ++d, p *= s) V(i, d) = p;
  }
  const Eigen::Map<const Eigen::VectorXd> y(x.data(), n);
  const Eigen::VectorXd coeff = V.colPivHouseholderQr().solve(y);
  Eigen::Map<Eigen::VectorXd>(out.data(), n) = y - V * coeff;
  return out;
}

}  // namespace roadfleet
