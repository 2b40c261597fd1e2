#include "roadfleet/campaign/speed_history.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace roadfleet {

SpeedHistory::SpeedHistory(SpeedMode mode, double lo, double hi, std::mt19937_64& rng, double horizon_s)
    : mode_(mode) {
  if (!(lo > 0) || !(hi >= lo))
    throw std::invalid_argument("SpeedHistory: need 0 < min <= max, got " + std::to_string(lo) + ", " +
                                std::to_string(hi) + " m/s");
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const auto uniform = [&](double a, double b) { return a + (b - a) * u01(rng); };
  switch (mode) {
    case SpeedMode::constant:
      mid_ = uniform(lo, hi);
      break;
    case SpeedMode::varying:
      mid_ = 0.5 * (lo + hi);
      amp_ = 0.5 * (hi - lo);
      t1_ = uniform(20.0, 40.0);
      t2_ = uniform(7.0, 13.0);
      p1_ = uniform(0.0, 2 * std::numbers::pi);
      p2_ = uniform(0.0, 2 * std::numbers::pi);
      break;
    case SpeedMode::stop_and_go: {
      const double span = hi - lo;
      bool high = u01(rng) < 0.5;
      double t = 0.0, v = high ? uniform(lo + 0.6 * span, hi) : uniform(lo, lo + 0.3 * span);
      while (t <= horizon_s) {
        knot_t_s_.push_back(t);
        knot_v_mps_.push_back(v);
        t += uniform(2.0, 10.0);  // hold
        knot_t_s_.push_back(t);
        knot_v_mps_.push_back(v);
        high = !high;
        const double next = high ? uniform(lo + 0.6 * span, hi) : uniform(lo, lo + 0.3 * span);
        // Half-cosine ramp: peak acceleration pi/2 |dv| / T.
        const double accel = uniform(0.8, 2.0);
        t += std::max(0.5, 0.5 * std::numbers::pi * std::abs(next - v) / accel);
        v = next;
      }
      break;
    }
  }
}

double SpeedHistory::at(double t) const {
  switch (mode_) {
    case SpeedMode::constant:
      return mid_;
    case SpeedMode::varying:
      return mid_ + amp_ * (0.6 * std::sin(2 * std::numbers::pi * t / t1_ + p1_) +
                            0.4 * std::sin(2 * std::numbers::pi * t / t2_ + p2_));
    case SpeedMode::stop_and_go: {
      if (t >= knot_t_s_.back()) return knot_v_mps_.back();
      if (t <= knot_t_s_.front()) return knot_v_mps_.front();
      const auto it = std::upper_bound(knot_t_s_.begin(), knot_t_s_.end(), t);
      const std::size_t i = static_cast<std::size_t>(it - knot_t_s_.begin()) - 1;
      const double f = (t - knot_t_s_[i]) / (knot_t_s_[i + 1] - knot_t_s_[i]);
      const double w = 0.5 - 0.5 * std::cos(std::numbers::pi * f);
      return knot_v_mps_[i] + w * (knot_v_mps_[i + 1] - knot_v_mps_[i]);
    }
  }
  return mid_;
}

}  // namespace roadfleet
