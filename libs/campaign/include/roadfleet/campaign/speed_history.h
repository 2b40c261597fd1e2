#pragma once
// How a vehicle's speed varies over one pass (the campaign's speed axis).
//  - constant: one speed drawn uniformly in [min, max].
//  - varying: mid + amp (0.6 sin(2 pi t / T1 + p1) + 0.4 sin(2 pi t / T2 + p2)), mid and amp
//    spanning [min, max], T1 in [20, 40] s, T2 in [7, 13] s (gentle traffic flow).
//  - stop_and_go: cruising phases at a "high" speed in the upper 40 % of [min, max] and
//    slowdowns to a "low" speed in the lowest 30 %, alternating; each change follows a
//    half-cosine with a peak acceleration drawn in [0.8, 2.0] m/s^2 (ordinary urban
//    driving; Gillespie 1992 gives ~2-3 m/s^2 as firm braking), each level is held for
//    2-10 s. No full stops: min should stay >= ~3 m/s so the pass keeps moving.
// The speed is within [min, max] at every instant for all three modes.
#include <random>
#include <vector>

namespace roadfleet {

enum class SpeedMode { constant, varying, stop_and_go };

class SpeedHistory {
 public:
  /// Draws the history's random parameters from rng; throws std::invalid_argument unless
  /// 0 < min <= max. stop_and_go knots are drawn up to horizon_s; after it the speed holds.
  SpeedHistory(SpeedMode mode, double min_mps, double max_mps, std::mt19937_64& rng, double horizon_s = 1200.0);
  /// Speed at time t >= 0 from the start of the drive (the run-up before recording).
  double at(double t_s) const;

 private:
  SpeedMode mode_;
  double mid_ = 0, amp_ = 0, t1_ = 1, t2_ = 1, p1_ = 0, p2_ = 0;
  /// stop_and_go: knots (time, speed); half-cosine from each knot to the next.
  std::vector<double> knot_t_s_, knot_v_mps_;
};

}  // namespace roadfleet
