#include "roadfleet/passfile/pass_kinematics.h"

#include <stdexcept>

namespace roadfleet {

std::vector<double> speed_at_samples(const Pass& pass) {
  if (pass.fixes.empty()) throw std::invalid_argument("speed_at_samples: pass " + pass.pass_id() + " has no GPS fix");
  const std::size_t n = pass.t_s.size();
  std::vector<double> v(n);
  const auto& fx = pass.fixes;
  for (const auto& f : fx)
    if (f.sample_index >= n) throw std::invalid_argument("speed_at_samples: fix beyond the last sample");
  std::size_t k = 0;  // fixes[k] is the first fix at or after sample i
  for (std::size_t i = 0; i < n; ++i) {
    while (k < fx.size() && fx[k].sample_index < i) ++k;
    if (k == 0) {
      v[i] = fx.front().speed_mps;
    } else if (k == fx.size()) {
      v[i] = fx.back().speed_mps;
    } else {
      const GpsFix& a = fx[k - 1];
      const GpsFix& b = fx[k];
      const double ta = pass.t_s[a.sample_index], tb = pass.t_s[b.sample_index];
      const double w = tb > ta ? (pass.t_s[i] - ta) / (tb - ta) : 1.0;
      v[i] = a.speed_mps + w * (b.speed_mps - a.speed_mps);
    }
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
