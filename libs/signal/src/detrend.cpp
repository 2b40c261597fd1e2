#include "roadfleet/signal/detrend.h"

#include <Eigen/Dense>
#include <stdexcept>
#include <string>

namespace roadfleet {

void detrend_polynomial_in_place(std::span<double> x, int degree) {
  if (degree < 0 || degree > kMaxDetrendDegree)
    throw std::invalid_argument("detrend_polynomial: degree must be 0.." + std::to_string(kMaxDetrendDegree));
  const std::size_t n = x.size();
  if (n <= static_cast<std::size_t>(degree)) return;
  // Normal equations in one pass over the samples, with the abscissa scaled to [-1, 1]
  // so that the monomial Gram matrix stays well conditioned for the low degrees used.
  using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDetrendDegree + 1, kMaxDetrendDegree + 1>;
  using SmallVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDetrendDegree + 1, 1>;
  const int m = degree + 1;
  // Power sums: the Gram matrix of the monomial basis is Hankel, G(r, c) = sum s^(r+c).
  double power_sum[2 * kMaxDetrendDegree + 1] = {};
  double moment[kMaxDetrendDegree + 1] = {};
  const double scale = n > 1 ? 2.0 / static_cast<double>(n - 1) : 0.0;
  const double shift = n > 1 ? 1.0 : 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = scale * static_cast<double>(i) - shift;
    double p = 1.0;
    for (int d = 0; d < 2 * m - 1; ++d, p *= s) {
      power_sum[d] += p;
      if (d < m) moment[d] += x[i] * p;
    }
  }
  Small gram(m, m);
  SmallVec rhs(m);
  for (int r = 0; r < m; ++r) {
    rhs(r) = moment[r];
    for (int c = 0; c < m; ++c) gram(r, c) = power_sum[r + c];
  }
  const SmallVec coeff = gram.ldlt().solve(rhs);
  for (std::size_t i = 0; i < n; ++i) {
    const double s = scale * static_cast<double>(i) - shift;
    double fit = 0.0;
    for (int d = m - 1; d >= 0; --d) fit = fit * s + coeff(d);  // Horner
    x[i] -= fit;
  }
}

std::vector<double> detrend_polynomial(std::span<const double> x, int degree) {
  std::vector<double> out(x.begin(), x.end());
  detrend_polynomial_in_place(out, degree);
  return out;
}

}  // namespace roadfleet
