#include "roadfleet/geo/map_matching.h"

#include "roadfleet/signal/random_walk_smoother.h"
#include "roadfleet/signal/statistics.h"

#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/LocalCartesian.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "roadfleet/passfile/pass_kinematics.h"

namespace roadfleet {

struct NetworkProjector::PlanarRoad {
  GeographicLib::LocalCartesian frame;
  std::vector<double> x, y;  // east, north of each vertex [m]
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0;
};

NetworkProjector::NetworkProjector(const RoadNetwork& net) : net_(&net) {
  for (const Road& road : net.roads()) {
    PlanarRoad pr{GeographicLib::LocalCartesian(road.vertices[0].lat_deg, road.vertices[0].lon_deg, 0.0), {}, {}};
    for (const GeoPoint& v : road.vertices) {
      double x = 0, y = 0, z = 0;
      pr.frame.Forward(v.lat_deg, v.lon_deg, 0.0, x, y, z);
      pr.x.push_back(x);
      pr.y.push_back(y);
    }
    pr.xmin = *std::min_element(pr.x.begin(), pr.x.end());
    pr.xmax = *std::max_element(pr.x.begin(), pr.x.end());
    pr.ymin = *std::min_element(pr.y.begin(), pr.y.end());
    pr.ymax = *std::max_element(pr.y.begin(), pr.y.end());
    roads_.push_back(std::move(pr));
  }
}

NetworkProjector::~NetworkProjector() = default;

namespace {

struct SegmentFoot {
  double dist = 0, chainage = 0, lateral = 0, heading = 0;
};

SegmentFoot foot_on_segment(const std::vector<double>& xs, const std::vector<double>& ys, const Road& road,
                            std::size_t i, double px, double py) {
  const double ax = xs[i], ay = ys[i];
  const double dx = xs[i + 1] - ax, dy = ys[i + 1] - ay;
  const double l2 = dx * dx + dy * dy;
  double u = l2 > 0 ? ((px - ax) * dx + (py - ay) * dy) / l2 : 0.0;
  u = std::clamp(u, 0.0, 1.0);
  const double fx = ax + u * dx, fy = ay + u * dy;
  SegmentFoot f;
  f.dist = std::hypot(px - fx, py - fy);
  f.chainage = road.chainage_m[i] + u * (road.chainage_m[i + 1] - road.chainage_m[i]);
  const double cross = dx * (py - ay) - dy * (px - ax);
  f.lateral = cross >= 0 ? f.dist : -f.dist;
  double az = std::atan2(dx, dy) * 180.0 / std::numbers::pi;
  if (az < 0) az += 360.0;
  f.heading = az;
  return f;
}

}  // namespace

RoadProjection NetworkProjector::project(std::size_t r, GeoPoint p) const {
  const PlanarRoad& pr = roads_.at(r);
  const Road& road = net_->roads()[r];
  double px = 0, py = 0, pz = 0;
  pr.frame.Forward(p.lat_deg, p.lon_deg, 0.0, px, py, pz);
  RoadProjection best;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < pr.x.size(); ++i) {
    const SegmentFoot f = foot_on_segment(pr.x, pr.y, road, i, px, py);
    if (f.dist < best_d) {
      best_d = f.dist;
      best = {r, i, f.chainage, f.lateral, f.heading};
    }
  }
  return best;
}

std::vector<RoadProjection> NetworkProjector::candidates(std::size_t r, GeoPoint p, double max_lateral_m) const {
  const PlanarRoad& pr = roads_.at(r);
  const Road& road = net_->roads()[r];
  double px = 0, py = 0, pz = 0;
  pr.frame.Forward(p.lat_deg, p.lon_deg, 0.0, px, py, pz);
  std::vector<RoadProjection> all;
  if (px < pr.xmin - max_lateral_m || px > pr.xmax + max_lateral_m || py < pr.ymin - max_lateral_m ||
      py > pr.ymax + max_lateral_m)
    return all;
  for (std::size_t i = 0; i + 1 < pr.x.size(); ++i) {
    const SegmentFoot f = foot_on_segment(pr.x, pr.y, road, i, px, py);
    if (f.dist <= max_lateral_m) all.push_back({r, i, f.chainage, f.lateral, f.heading});
  }
  std::sort(all.begin(), all.end(),
            [](const RoadProjection& a, const RoadProjection& b) { return std::abs(a.lateral_m) < std::abs(b.lateral_m); });
  std::vector<RoadProjection> out;
  for (const auto& c : all) {
    const bool near_kept = std::any_of(out.begin(), out.end(), [&](const RoadProjection& k) {
      return std::abs(k.chainage_m - c.chainage_m) < 2.0 * max_lateral_m;
    });
    if (!near_kept) out.push_back(c);
  }
  return out;
}

std::optional<RoadProjection> NetworkProjector::nearest(GeoPoint p, double max_lateral_m) const {
  std::optional<RoadProjection> best;
  for (std::size_t r = 0; r < roads_.size(); ++r) {
    const auto c = candidates(r, p, max_lateral_m);
    if (!c.empty() && (!best || std::abs(c.front().lateral_m) < std::abs(best->lateral_m))) best = c.front();
  }
  return best;
}

namespace {

// The shared median, 0 for no samples (callers then have nothing to offset).
double median(const std::vector<double>& v) { return v.empty() ? 0.0 : roadfleet::median(std::span<const double>(v)); }

struct Run {
  std::size_t road = 0;
  std::vector<std::size_t> fixes;  // accepted fix indices, increasing
};

struct LineFit {
  double a = 0, b = 1;
  std::vector<bool> inlier;
};

/// Least squares of c = a + b s over the inliers; b fixed to `sign` unless free_b.
void solve(const std::vector<double>& s, const std::vector<double>& c, double sign, bool free_b, LineFit& f) {
  double n = 0, ss = 0, sc = 0, sss = 0, ssc = 0;
  for (std::size_t j = 0; j < s.size(); ++j) {
    if (!f.inlier[j]) continue;
    n += 1;
    ss += s[j];
    sc += c[j];
    sss += s[j] * s[j];
    ssc += s[j] * c[j];
  }
  if (n == 0) return;
  const double var = sss / n - (ss / n) * (ss / n);
  if (free_b && n >= 3 && var > 1.0) {
    f.b = (ssc / n - (ss / n) * (sc / n)) / var;
    f.a = sc / n - f.b * ss / n;
  } else {
    f.b = sign;
    f.a = (sc - sign * ss) / n;
  }
}

/// Robust sigma 1.4826·MAD, floored.
double robust_sigma(const std::vector<double>& r, double floor) { return std::max(roadfleet::robust_sigma(r), floor); }

/// Along-road fit with outlier rejection; fixes whose lateral distance is an outlier
/// (vehicle leaving the road, multipath across the road) are excluded throughout.
LineFit robust_fit(const std::vector<double>& s, const std::vector<double>& c, const std::vector<double>& lateral,
                   double sign, bool free_b, const MapMatchingOptions& opt) {
  LineFit f;
  f.b = sign;
  std::vector<double> d(s.size());
  for (std::size_t j = 0; j < s.size(); ++j) d[j] = c[j] - sign * s[j];
  f.a = median(d);  // robust start
  f.inlier.assign(s.size(), true);
  const double lat_med = median(lateral);
  const double lat_sigma = robust_sigma(lateral, opt.min_sigma_m);
  std::vector<bool> lat_ok(s.size());
  for (std::size_t j = 0; j < s.size(); ++j)
    lat_ok[j] = std::abs(lateral[j] - lat_med) <= opt.lateral_outlier_sigmas * lat_sigma;
  std::vector<double> r(s.size());
  for (int iter = 0; iter < 30; ++iter) {
    for (std::size_t j = 0; j < s.size(); ++j) r[j] = c[j] - (f.a + f.b * s[j]);
    // First MAD (robust start), then the RMS of the current inliers (more efficient).
    double sigma = robust_sigma(r, opt.min_sigma_m);
    if (iter > 0) {
      double sum = 0;
      std::size_t k = 0;
      for (std::size_t j = 0; j < s.size(); ++j)
        if (f.inlier[j]) sum += r[j] * r[j], ++k;
      if (k > 2) sigma = std::max(std::sqrt(sum / double(k - 1)), opt.min_sigma_m);
    }
    std::vector<bool> in(s.size());
    std::size_t n_in = 0;
    for (std::size_t j = 0; j < s.size(); ++j)
      n_in += (in[j] = lat_ok[j] && std::abs(r[j]) <= opt.outlier_sigmas * sigma);
    if (n_in < 2) break;
    const bool changed = in != f.inlier || iter == 0;
    f.inlier = std::move(in);
    solve(s, c, sign, free_b, f);
    if (!changed) break;
  }
  return f;
}

/// Variance of the distance error that the trapezoid of the fix speeds accumulates
/// between fixes j1 < j2, for independent speed errors of std sigma at every fix: each
/// interval [t_i, t_i+1] contributes (e_i + e_i+1) / 2 · (t_i+1 - t_i).
double speed_walk_variance(const Pass& pass, std::size_t j1, std::size_t j2, double sigma_mps) {
  const auto t = [&](std::size_t j) { return pass.t_s[pass.fixes[j].sample_index]; };
  double var = 0;
  for (std::size_t j = j1; j <= j2; ++j) {
    const double before = j > j1 ? t(j) - t(j - 1) : 0.0, after = j < j2 ? t(j + 1) - t(j) : 0.0;
    const double coefficient = 0.5 * (before + after);
    var += coefficient * coefficient;
  }
  return var * sigma_mps * sigma_mps;
}

/// White-noise-equivalent along-road variance of the fixes' own error. GNSS errors are
/// not white (a receiver's error is close to first-order Gauss-Markov with a correlation
/// time of 10-60 s), and a smoother told the short-term variance of such an error follows
/// it, stretching the chainage by metres within a section. Modelled as AR(1) with
/// variance s2 and lag-one correlation phi between consecutive fixes:
///   E[(y_k - y_k-1)^2] = 2 s2 (1 - phi) + step_k  ->  r_w = s2 (1 - phi)
///   E[y^2] about the fit = s2 + (random walk's share, about sum(step) / 6)  ->  r_t = s2
/// and the smoother gets its spectral density at zero frequency, the variance of white
/// noise that averages out as slowly: s2 (1 + phi) / (1 - phi) = r_t (2 r_t - r_w) / r_w.
/// For white errors r_t = r_w and this is r_w. The realised random walk makes r_t noisy
/// (one realisation's variance about its mean), so the correction is applied only where
/// the errors are clearly correlated, r_t > kCorrelatedRatio r_w (phi > 0.75); below, r_w
/// as for white errors. Floored at kMinGpsSigma_m^2.
double gps_error_variance(const std::vector<double>& y, const std::vector<double>& step) {
  constexpr double kMinGpsSigma_m = 0.01;
  constexpr double kFloor = kMinGpsSigma_m * kMinGpsSigma_m;
  if (y.size() < 3) return kFloor;
  double sum_diff = 0, sum_step = 0, sum_sq = 0, mean = 0;
  for (double v : y) mean += v / double(y.size());
  for (std::size_t k = 0; k < y.size(); ++k) {
    sum_sq += (y[k] - mean) * (y[k] - mean);
    if (k == 0) continue;
    sum_diff += (y[k] - y[k - 1]) * (y[k] - y[k - 1]) - step[k];
    sum_step += step[k];
  }
  const double r_w = std::max(0.5 * sum_diff / double(y.size() - 1), kFloor);
  const double r_t = std::max(sum_sq / double(y.size() - 1) - sum_step / 6.0, r_w);
  constexpr double kCorrelatedRatio = 4.0;
  if (r_t <= kCorrelatedRatio * r_w) return r_w;
  return std::max(r_t * (2.0 * r_t - r_w) / r_w, kFloor);
}

}  // namespace

std::vector<MatchedSpan> match_pass(const NetworkProjector& proj, const Pass& pass, const MapMatchingOptions& opt) {
  const std::vector<double> dist = distance_from_speed(pass);  // throws without fixes
  const RoadNetwork& net = proj.network();
  const std::size_t n_roads = net.roads().size();
  const auto& fixes = pass.fixes;
  const std::size_t n_fix = fixes.size();

  // Candidates of every fix on every road.
  std::vector<std::vector<std::vector<RoadProjection>>> cand(n_fix, std::vector<std::vector<RoadProjection>>(n_roads));
  for (std::size_t j = 0; j < n_fix; ++j)
    for (std::size_t r = 0; r < n_roads; ++r)
      cand[j][r] = proj.candidates(r, {fixes[j].lat_deg, fixes[j].lon_deg}, opt.max_lateral_m);

  // Runs of fixes per road, with hysteresis.
  std::vector<Run> runs;
  const std::size_t none = std::numeric_limits<std::size_t>::max();
  std::size_t cur = none, streak = 0;
  for (std::size_t j = 0; j < n_fix; ++j) {
    if (cur != none && !cand[j][cur].empty()) {
      runs.back().fixes.push_back(j);
      streak = 0;
      continue;
    }
    std::size_t best = none;
    double best_lat = std::numeric_limits<double>::infinity();
    for (std::size_t r = 0; r < n_roads; ++r)
      if (!cand[j][r].empty() && std::abs(cand[j][r].front().lateral_m) < best_lat) {
        best_lat = std::abs(cand[j][r].front().lateral_m);
        best = r;
      }
    if (best != none) {
      cur = best;
      runs.push_back({best, {j}});
      streak = 0;
    } else if (++streak >= opt.off_road_fixes_to_split) {
      cur = none;
    }
  }

  std::vector<MatchedSpan> spans;
  for (const Run& run : runs) {
    const std::size_t m = run.fixes.size();
    if (m < opt.min_fixes) continue;
    const Road& road = net.roads()[run.road];
    std::vector<double> s(m), c(m), lat(m);
    std::vector<std::size_t> choice(m, 0);
    for (std::size_t k = 0; k < m; ++k) {
      s[k] = dist[fixes[run.fixes[k]].sample_index];
      c[k] = cand[run.fixes[k]][run.road][0].chainage_m;
      lat[k] = cand[run.fixes[k]][run.road][0].lateral_m;
    }
    if (s.back() - s.front() < opt.min_progress_m) continue;
    // Direction: median slope of chainage over distance for pairs half the run apart.
    std::vector<double> slopes;
    const std::size_t h = std::max<std::size_t>(1, m / 2);
    for (std::size_t k = 0; k + h < m; ++k)
      if (s[k + h] - s[k] > 1.0) slopes.push_back((c[k + h] - c[k]) / (s[k + h] - s[k]));
    if (slopes.empty()) continue;
    const double sign = median(slopes) >= 0 ? 1.0 : -1.0;

    LineFit fit;
    for (int pass_no = 0; pass_no < 4; ++pass_no) {
      fit = robust_fit(s, c, lat, sign, opt.fit_speed_scale, opt);
      if (opt.fit_speed_scale && std::abs(std::abs(fit.b) - 1.0) > opt.max_speed_scale_error)
        fit = robust_fit(s, c, lat, sign, false, opt);
      // Re-assign each fix to the candidate nearest the fitted chainage.
      bool changed = false;
      for (std::size_t k = 0; k < m; ++k) {
        const auto& cs = cand[run.fixes[k]][run.road];
        const double pred = fit.a + fit.b * s[k];
        std::size_t bestc = 0;
        for (std::size_t q = 1; q < cs.size(); ++q)
          if (std::abs(cs[q].chainage_m - pred) < std::abs(cs[bestc].chainage_m - pred)) bestc = q;
        if (bestc != choice[k]) {
          choice[k] = bestc;
          c[k] = cs[bestc].chainage_m;
          lat[k] = cs[bestc].lateral_m;
          changed = true;
        }
      }
      if (!changed) break;
    }

    MatchedSpan span;
    span.road_id = road.road_id;
    span.road_index = run.road;
    span.forward = fit.b > 0;
    span.offset_m = fit.a;
    span.speed_scale = std::abs(fit.b);
    double lat2 = 0;
    for (std::size_t k = 0; k < m; ++k)
      if (fit.inlier[k]) {
        ++span.fixes_used;
        const double l = cand[run.fixes[k]][run.road][choice[k]].lateral_m;
        lat2 += l * l;
      }
    span.lateral_rms_m = span.fixes_used ? std::sqrt(lat2 / double(span.fixes_used)) : 0.0;
    span.fixes_rejected = (run.fixes.back() - run.fixes.front() + 1) - span.fixes_used;
    if (span.fixes_used < std::max<std::size_t>(opt.min_fixes, 2)) continue;

    // Span from the first to the last inlier fix; to the pass ends if every fix before
    // (after) it belongs to this run.
    std::size_t k_first = 0, k_last = m - 1;
    while (!fit.inlier[k_first]) ++k_first;
    while (!fit.inlier[k_last]) --k_last;
    std::size_t first = fixes[run.fixes[k_first]].sample_index;
    std::size_t last = fixes[run.fixes[k_last]].sample_index;
    if (run.fixes[k_first] == k_first) first = 0;
    if (run.fixes[k_last] + (m - 1 - k_last) == n_fix - 1 && run.fixes.back() == n_fix - 1) last = pass.size() - 1;
    // The fit's residual at the inlier fixes still holds the random walk that integrating
    // noisy speeds leaves; smoothed against the fixes' white error it is added back.
    std::vector<std::size_t> at_sample;  // of the inlier fixes (at least 2, see above)
    std::vector<double> residual, step;
    for (std::size_t k = 0, previous = 0; k < m; ++k) {
      if (!fit.inlier[k]) continue;
      step.push_back(residual.empty()
                         ? 0.0
                         : speed_walk_variance(pass, run.fixes[previous], run.fixes[k], opt.speed_error_mps));
      residual.push_back(c[k] - (fit.a + fit.b * s[k]));
      at_sample.push_back(fixes[run.fixes[k]].sample_index);
      previous = k;
    }
    const std::vector<double> correction = opt.speed_error_mps > 0
                                               ? smooth_random_walk(residual, step, gps_error_variance(residual, step))
                                               : std::vector<double>(residual.size(), 0.0);
    double sum_sq = 0;
    for (std::size_t u = 0; u < residual.size(); ++u) sum_sq += std::pow(residual[u] - correction[u], 2);
    span.residual_rms_m = std::sqrt(sum_sq / double(residual.size()));
    // Linear in samples between the inlier fixes, held beyond the first and last.
    auto correction_at = [&](std::size_t i) {
      const auto it = std::upper_bound(at_sample.begin(), at_sample.end(), i);
      if (it == at_sample.begin()) return correction.front();
      if (it == at_sample.end()) return correction.back();
      const std::size_t hi = static_cast<std::size_t>(it - at_sample.begin());
      const double w = double(i - at_sample[hi - 1]) / double(at_sample[hi] - at_sample[hi - 1]);
      return correction[hi - 1] + w * (correction[hi] - correction[hi - 1]);
    };
    auto chain = [&](std::size_t i) { return fit.a + fit.b * dist[i] + correction_at(i); };
    auto on_road = [&](std::size_t i) {
      const double v = chain(i);
      return v >= 0.0 && v <= road.length_m();
    };
    while (first <= last && !on_road(first)) ++first;
    while (last > first && !on_road(last)) --last;
    if (first > last || !on_road(first)) continue;
    span.first_sample = first;
    span.last_sample = last;
    span.chainage_m.resize(last - first + 1);
    for (std::size_t i = first; i <= last; ++i) span.chainage_m[i - first] = chain(i);
    // A stopped vehicle: the correction may step back where the speed is zero.
    for (std::size_t i = 1; i < span.chainage_m.size(); ++i)
      span.chainage_m[i] = fit.b > 0 ? std::max(span.chainage_m[i], span.chainage_m[i - 1])
                                     : std::min(span.chainage_m[i], span.chainage_m[i - 1]);
    spans.push_back(std::move(span));
  }
  return spans;
}

std::vector<MatchedSpan> match_pass(const RoadNetwork& net, const Pass& pass, const MapMatchingOptions& options) {
  const NetworkProjector proj(net);
  return match_pass(proj, pass, options);
}

std::vector<MatchedSpan> continue_through_junctions(const RoadNetwork& net, const Pass& pass,
                                                    const std::vector<MatchedSpan>& spans, const JunctionOptions& opt) {
  std::vector<MatchedSpan> out = spans;
  if (spans.size() < 2 || !(opt.continuation_m > 0)) return out;
  const std::vector<double> dist = distance_from_speed(pass);
  const GeographicLib::Geodesic& geod = GeographicLib::Geodesic::WGS84();
  for (std::size_t k = 0; k + 1 < spans.size(); ++k) {
    const MatchedSpan& a = spans[k];
    const MatchedSpan& b = spans[k + 1];
    if (b.first_sample <= a.last_sample || a.chainage_m.empty() || b.chainage_m.empty()) continue;
    const Road& ra = net.roads()[a.road_index];
    const Road& rb = net.roads()[b.road_index];
    // A leaves at the end it drives towards, B enters at the end it drives away from.
    const double ea = a.forward ? ra.length_m() : 0.0, sa = a.forward ? 1.0 : -1.0;
    const double eb = b.forward ? 0.0 : rb.length_m(), sb = b.forward ? 1.0 : -1.0;
    const GeoPoint pa = a.forward ? ra.vertices.back() : ra.vertices.front();
    const GeoPoint pb = b.forward ? rb.vertices.front() : rb.vertices.back();
    double gap_m = 0;
    geod.Inverse(pa.lat_deg, pa.lon_deg, pb.lat_deg, pb.lon_deg, gap_m);
    if (gap_m > opt.tolerance_m) continue;
    const double to_junction_a = std::abs(ea - a.chainage_m.back());
    const double from_junction_b = std::abs(b.chainage_m.front() - eb);
    const double travelled = dist[b.first_sample] - dist[a.last_sample];
    const double placed = to_junction_a + from_junction_b;
    if (!(travelled >= 0) || std::abs(travelled - placed) > std::max(10.0, 0.25 * travelled)) continue;
    const double scale = travelled > 1e-6 ? placed / travelled : 1.0;
    // Distance driven past the junction at sample i (negative before it), on the
    // speed-integrated distance between A's last and B's first sample, B's chainage after.
    const auto past_junction = [&](std::size_t i) {
      if (i <= a.last_sample) return -std::abs(a.chainage_m[i - a.first_sample] - ea);
      if (i >= b.first_sample) return std::abs(b.chainage_m[i - b.first_sample] - eb);
      return scale * (dist[i] - dist[a.last_sample]) - to_junction_a;
    };
    MatchedSpan& ca = out[k];
    for (std::size_t i = a.last_sample + 1; i <= b.last_sample; ++i) {
      const double d = past_junction(i);
      if (d > opt.continuation_m) break;
      ca.chainage_m.push_back(ea + sa * d);
      ca.last_sample = i;
      if (d > 0) ++ca.run_out_samples;
    }
    MatchedSpan& cb = out[k + 1];
    std::vector<double> before;
    std::size_t first = cb.first_sample;
    for (std::size_t i = b.first_sample; i-- > a.first_sample;) {
      const double d = past_junction(i);
      if (-d > opt.continuation_m) break;
      before.push_back(eb + sb * d);
      first = i;
      if (d < 0) ++cb.lead_in_samples;
    }
    std::reverse(before.begin(), before.end());
    before.insert(before.end(), cb.chainage_m.begin(), cb.chainage_m.end());
    cb.chainage_m = std::move(before);
    cb.first_sample = first;
    // Keep the chainage monotonic across the joint (the two fits meet within metres).
    for (MatchedSpan* s : {&ca, &cb})
      for (std::size_t i = 1; i < s->chainage_m.size(); ++i)
        s->chainage_m[i] = s->forward ? std::max(s->chainage_m[i], s->chainage_m[i - 1])
                                      : std::min(s->chainage_m[i], s->chainage_m[i - 1]);
  }
  return out;
}

std::vector<bool> matched_samples(const std::vector<MatchedSpan>& spans, std::size_t sample_count) {
  std::vector<bool> m(sample_count, false);
  for (const auto& s : spans)
    for (std::size_t i = s.first_sample; i <= s.last_sample && i < sample_count; ++i) m[i] = true;
  return m;
}

}  // namespace roadfleet
