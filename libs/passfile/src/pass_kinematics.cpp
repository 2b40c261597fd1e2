#include "roadfleet/passfile/pass_kinematics.h"

#include <algorithm>
#include <stdexcept>

#include <boost/math/interpolators/makima.hpp>

namespace roadfleet {

std::vector<double> speed_at_samples(const Pass& pass) {
  if (pass.fixes.empty()) throw std::invalid_argument("speed_at_samples: pass " + pass.pass_id() + " has no GPS fix");
  const std::size_t n = pass.t_s.size();
  const auto& fx = pass.fixes;
  std::vector<double> t_fix, v_fix;
  for (const auto& f : fx) {
    if (f.sample_index >= n) throw std::invalid_argument("speed_at_samples: fix beyond the last sample");
    const double t = pass.t_s[f.sample_index];
    if (!t_fix.empty() && t <= t_fix.back()) continue;  // one speed per instant
    t_fix.push_back(t);
    v_fix.push_back(f.speed_mps);
  }
  std::vector<double> v(n);
  if (t_fix.size() < 4) {  // too few for the cubic: piecewise linear, held at the ends
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double t = pass.t_s[i];
      while (k < t_fix.size() && t_fix[k] < t) ++k;
      if (k == 0) v[i] = v_fix.front();
      else if (k == t_fix.size()) v[i] = v_fix.back();
      else v[i] = v_fix[k - 1] + (t - t_fix[k - 1]) / (t_fix[k] - t_fix[k - 1]) * (v_fix[k] - v_fix[k - 1]);
    }
    return v;
  }
  const double t_first = t_fix.front(), t_last = t_fix.back();
  const boost::math::interpolators::makima<std::vector<double>> spline(std::move(t_fix), std::move(v_fix));
  const double slope_first = spline.prime(t_first), slope_last = spline.prime(t_last);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = pass.t_s[i];
    double value;
    if (t < t_first) value = spline(t_first) + slope_first * std::max(t - t_first, -kMaxSpeedExtrapolation_s);
    else if (t > t_last) value = spline(t_last) + slope_last * std::min(t - t_last, kMaxSpeedExtrapolation_s);
    else value = spline(t);
    v[i] = std::max(0.0, value);
  }
  return v;
}

std::vector<double> distance_from_speed(const Pass& pass) {
  const std::vector<double> v = speed_at_samples(pass);
  std::vector<double> d(v.size(), 0.0);
  for (std::size_t i = 1; i < v.size(); ++i) d[i] = d[i - 1] + 0.5 * (v[i - 1] + v[i]) * (pass.t_s[i] - pass.t_s[i - 1]);
  return d;
}

double nominal_sample_interval_s(const Pass& pass) {
  const std::size_t n = pass.t_s.size();
  return n > 1 ? (pass.t_s.back() - pass.t_s.front()) / double(n - 1) : 0.0;
}

}  // namespace roadfleet
