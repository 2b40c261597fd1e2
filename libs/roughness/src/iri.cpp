#include "roadfleet/roughness/iri.h"

#include <unsupported/Eigen/MatrixFunctions>
#include <algorithm>
#include <stdexcept>
#include <string>

#include "roadfleet/road/tyre_patch.h"

namespace roadfleet {

QuarterCarStep quarter_car_step(double dx_m, const IriOptions& o) {
  if (!(dx_m > 0) || !(o.speed_mps > 0))
    throw std::invalid_argument("quarter_car_step: need dx > 0 and speed > 0, got dx " + std::to_string(dx_m) +
                                " m, speed " + std::to_string(o.speed_mps) + " m/s");
  const QuarterCar& q = o.car;
  Eigen::Matrix<double, 5, 5> m = Eigen::Matrix<double, 5, 5>::Zero();
  // A and b of Sayers' slope formulation; columns [Z1..Z4, input].
  m.block<4, 4>(0, 0) << 0, 1, 0, 0,
                         -q.k2, -q.c, q.k2, q.c,
                         0, 0, 0, 1,
                         q.k2 / q.mu, q.c / q.mu, -(q.k1 + q.k2) / q.mu, -q.c / q.mu;
  m(3, 4) = q.k1 / q.mu;
  const Eigen::Matrix<double, 5, 5> e = (m * (dx_m / o.speed_mps)).exp();
  return {e.block<4, 4>(0, 0), e.block<4, 1>(0, 4)};
}

GoldenCar::GoldenCar(double initial_slope, const IriOptions& options)
    : options_(options), z_(initial_slope, 0.0, initial_slope, 0.0) {}

double GoldenCar::step(double dx_m, double slope) {
  if (std::abs(dx_m - last_dx_m_) > 1e-12 * dx_m) {
    const auto hit = std::find_if(cache_.begin(), cache_.begin() + static_cast<std::ptrdiff_t>(cached_),
                                  [&](const auto& c) { return c.first == dx_m; });
    if (hit != cache_.begin() + static_cast<std::ptrdiff_t>(cached_)) {
      step_ = hit->second;
    } else {
      step_ = quarter_car_step(dx_m, options_);
      cache_[next_slot_] = {dx_m, step_};
      next_slot_ = (next_slot_ + 1) % kCachedSteps;
      cached_ = std::min(cached_ + 1, kCachedSteps);
    }
    last_dx_m_ = dx_m;
  }
  z_ = step_.st * z_ + step_.pr * slope;
  return z_(0) - z_(2);
}

namespace {

void validate_input(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size())
    throw std::invalid_argument("IRI: " + std::to_string(x.size()) + " chainages but " + std::to_string(y.size()) +
                                " elevations");
  if (x.size() < 2) throw std::invalid_argument("IRI: need at least 2 profile samples");
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
      throw std::invalid_argument("IRI: non-finite chainage or elevation at index " + std::to_string(i));
    if (i > 0 && !(x[i] > x[i - 1]))
      throw std::invalid_argument("IRI: chainage not strictly increasing at index " + std::to_string(i) + " (" +
                                  std::to_string(x[i - 1]) + " then " + std::to_string(x[i]) + " m)");
  }
}

double median_interval(std::span<const double> x) {
  std::vector<double> d(x.size() - 1);
  for (std::size_t i = 0; i + 1 < x.size(); ++i) d[i] = x[i + 1] - x[i];
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

// k-point moving average centred on each sample (window [i - k/2, i - k/2 + k - 1]),
// shrinking to the largest symmetric window that fits near the ends.
std::vector<double> k_point_average(std::span<const double> y, std::size_t k) {
  const std::size_t n = y.size();
  std::vector<double> out(y.begin(), y.end());
  const std::size_t lo_half = k / 2, hi_half = k - 1 - k / 2;
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t a = lo_half, b = hi_half;
    if (i < lo_half || i + hi_half >= n) a = b = std::min({i, n - 1 - i, (k - 1) / 2});
    double s = 0;
    for (std::size_t j = i - a; j <= i + b; ++j) s += y[j];
    out[i] = s / static_cast<double>(a + b + 1);
  }
  return out;
}

std::vector<double> reference_sample_mean(std::span<const double> x, std::span<const double> y, double base) {
  const double h = 0.5 * base;
  bool needed = false;
  for (std::size_t i = 0; i + 1 < x.size(); ++i) needed = needed || x[i + 1] - x[i] <= h;
  if (!needed) return {};
  std::vector<double> out(y.begin(), y.end());
  std::size_t lo = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    while (x[lo] < x[i] - h) ++lo;
    double s = 0;
    std::size_t n = 0;
    for (std::size_t j = lo; j < x.size() && x[j] <= x[i] + h; ++j, ++n) s += out[j];
    out[i] = s / static_cast<double>(n);
  }
  return out;
}

// Smoothed elevations, or empty when the options leave the profile as it is.
std::vector<double> smooth(std::span<const double> x, std::span<const double> y, const IriOptions& o) {
  const double base = o.moving_average_base_m;
  switch (o.smoothing) {
    case IriSmoothing::None:
      return {};
    case IriSmoothing::ReferenceSampleMean:
      return reference_sample_mean(x, y, base);
    case IriSmoothing::Astm:
      break;
  }
  const double dx = median_interval(x);
  if (!(dx < base * (1 - 1e-9))) return {};
  bool uniform = true;
  for (std::size_t i = 0; i + 1 < x.size() && uniform; ++i) uniform = std::abs(x[i + 1] - x[i] - dx) <= 1e-5 * dx;
  if (!uniform) return moving_average(x, y, base);
  const auto k = static_cast<std::size_t>(std::lround(base / dx));
  if (k < 2) return {};
  return k_point_average(y, k);
}

// Linear interpolation at q in [x.front(), x.back()]; j is advanced to the interval.
double interp(std::span<const double> x, std::span<const double> y, double q, std::size_t& j) {
  while (j + 2 < x.size() && x[j + 1] < q) ++j;
  const double f = (q - x[j]) / (x[j + 1] - x[j]);
  return y[j] + std::clamp(f, 0.0, 1.0) * (y[j + 1] - y[j]);
}

}  // namespace

std::vector<IriSegment> iri_segments(std::span<const double> x, std::span<const double> y_in, double seg_len,
                                     double start, const IriOptions& o) {
  validate_input(x, y_in);
  if (!(seg_len > 0) || !std::isfinite(seg_len))
    throw std::invalid_argument("IRI: segment_length_m must be > 0, got " + std::to_string(seg_len));
  if (std::isnan(start)) start = x.front();
  if (!(start >= x.front() && start < x.back()))
    throw std::invalid_argument("IRI: start chainage " + std::to_string(start) + " m outside the profile [" +
                                std::to_string(x.front()) + ", " + std::to_string(x.back()) + ") m");

  const std::vector<double> smoothed = smooth(x, y_in, o);
  const std::span<const double> y = smoothed.empty() ? y_in : std::span<const double>(smoothed);

  const double rel_tol = 1e-9 * std::max(1.0, std::abs(x.back()));
  const auto n_seg = static_cast<std::size_t>(std::floor((x.back() - start) / seg_len + 1e-9));
  std::vector<IriSegment> out;
  if (n_seg == 0) return out;
  const double end = std::min(x.back(), start + static_cast<double>(n_seg) * seg_len);

  // Initial state from the slope over the first initial_slope_length_m.
  std::size_t j = 0;
  const double y_start = interp(x, y, start, j);
  const double l0 = std::min(o.initial_slope_length_m, x.back() - start);
  std::size_t j0 = j;
  const double slope0 = (interp(x, y, start + l0, j0) - y_start) / l0;
  GoldenCar car(slope0, o);

  // Walk the points: start, every sample strictly inside, boundaries inserted.
  double xp = start, yp = y_start, acc = 0.0;
  std::size_t k = 1;  // next boundary index
  std::size_t i = j;
  while (i < x.size() && x[i] <= start + rel_tol) ++i;
  while (k <= n_seg) {
    const double boundary = k == n_seg ? end : start + static_cast<double>(k) * seg_len;
    double xn, yn;
    bool at_boundary = false;
    if (i < x.size() && x[i] < boundary - rel_tol) {
      xn = x[i];
      yn = y[i];
      ++i;
    } else {
      at_boundary = true;
      xn = boundary;
      std::size_t jj = i > 0 ? i - 1 : 0;
      yn = interp(x, y, xn, jj);
      if (i < x.size() && std::abs(x[i] - boundary) <= rel_tol) {
        yn = y[i];
        ++i;
      }
    }
    const double dx = xn - xp;
    if (dx > 0) acc += std::abs(car.step(dx, (yn - yp) / dx)) * dx;
    xp = xn;
    yp = yn;
    if (at_boundary) {
      const double s0 = start + static_cast<double>(k - 1) * seg_len;
      out.push_back({s0, boundary, 1000.0 * acc / (boundary - s0)});
      acc = 0.0;
      ++k;
    }
  }
  return out;
}

std::vector<double> iri_filtered_slope(std::span<const double> x, std::span<const double> y_in, const IriOptions& o) {
  validate_input(x, y_in);
  const std::vector<double> smoothed = smooth(x, y_in, o);
  const std::span<const double> y = smoothed.empty() ? y_in : std::span<const double>(smoothed);
  const double l0 = std::min(o.initial_slope_length_m, x.back() - x.front());
  std::size_t j = 0;
  GoldenCar car((interp(x, y, x.front() + l0, j) - y.front()) / l0, o);
  std::vector<double> out(x.size(), 0.0);
  for (std::size_t i = 1; i < x.size(); ++i) {
    const double dx = x[i] - x[i - 1];
    out[i] = car.step(dx, (y[i] - y[i - 1]) / dx);
  }
  return out;
}

std::vector<IriSegment> iri_segments(const RoadProfile& p, double seg_len, double start, const IriOptions& o) {
  if (!(p.spacing_m > 0)) throw std::invalid_argument("IRI: profile spacing_m must be > 0");
  return iri_segments(p.chainages_m(), p.elevation_m, seg_len, start, o);
}

double iri_m_per_km(std::span<const double> x, std::span<const double> y, const IriOptions& o) {
  validate_input(x, y);
  return iri_segments(x, y, x.back() - x.front(), x.front(), o).at(0).iri_m_per_km;
}

double iri_m_per_km(const RoadProfile& p, const IriOptions& o) {
  if (!(p.spacing_m > 0)) throw std::invalid_argument("IRI: profile spacing_m must be > 0");
  return iri_m_per_km(p.chainages_m(), p.elevation_m, o);
}

}  // namespace roadfleet
