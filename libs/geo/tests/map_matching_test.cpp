#include <gtest/gtest.h>

#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <random>

#include "roadfleet/geo/map_matching.h"

namespace roadfleet {
namespace {

constexpr double kPi = std::numbers::pi;

/// A 2 km road: straight, clothoid, arc, clothoid, straight, 90° left turn (R ≈ 640 m).
const RoadNetwork& test_network() {
  static const GeneratedNetwork g = generate_road_network({smooth_curved_road_spec("R1", {53.3, -6.22}, 30.0, 2000.0, 90.0)});
  return g.network;
}

struct Scenario {
  double c0_m = 300;          ///< true chainage at t = 0
  double direction = 1;       ///< +1 fwd, -1 rev
  double duration_s = 50;
  double rate_hz = 200;
  double gps_hz = 1;
  /// Per axis (east, north). "3 m GPS noise" is taken as 3 m horizontal (2D) RMS,
  /// i.e. 3/sqrt(2) = 2.12 m per axis, unless a test says otherwise.
  double gps_sigma_m = 3.0 / std::sqrt(2.0);
  /// Correlation time of the position error (first-order Gauss-Markov per axis); 0: white.
  double gps_correlation_s = 0;
  double speed_sigma_mps = 0.05;
  double speed_scale = 1.0;   ///< reported speed = scale · true speed
  double gap_from_s = -1, gap_to_s = -1;  ///< no fixes in [from, to)
  double leave_at_s = -1;     ///< drive off the road at this time, 45° to the right
  std::uint32_t seed = 1;
  std::function<double(double)> speed = [](double t) { return 20.0 + 1.0 * std::sin(2 * kPi * t / 40.0); };
};

struct Truth {
  Pass pass;
  std::vector<double> chainage_m;  ///< true chainage (on-road samples)
  std::vector<bool> on_road;
};

Truth simulate(const Scenario& sc) {
  const Road& road = test_network().roads()[0];
  const GeoPoint o = road.vertices[0];
  GeographicLib::LocalCartesian lc(o.lat_deg, o.lon_deg, 0.0);
  std::mt19937 rng(sc.seed);
  std::normal_distribution<double> pos_noise(0.0, sc.gps_sigma_m), speed_noise(0.0, sc.speed_sigma_mps);
  Truth tr;
  Pass& p = tr.pass;
  p.vehicle_id = "veh-01";
  p.model = VehicleModel::sprung_mass;
  p.start_utc = "2026-12-01T10:00:00Z";
  const std::size_t n = std::size_t(sc.duration_s * sc.rate_hz) + 1;
  const std::size_t fix_every = std::size_t(std::lround(sc.rate_hz / sc.gps_hz));
  double d = 0, leave_x = 0, leave_y = 0, leave_d = 0, leave_az = 0;
  bool left = false;
  const double phi = sc.gps_correlation_s > 0 ? std::exp(-1.0 / (sc.gps_hz * sc.gps_correlation_s)) : 0.0;
  double ex = 0, ey = 0;
  if (sc.gps_correlation_s > 0) ex = pos_noise(rng), ey = pos_noise(rng);  // stationary start
  for (std::size_t i = 0; i < n; ++i) {
    const double t = double(i) / sc.rate_hz;
    if (i > 0) {
      const double t0 = double(i - 1) / sc.rate_hz;  // Simpson step of the true speed
      d += (sc.speed(t0) + 4 * sc.speed(0.5 * (t0 + t)) + sc.speed(t)) / 6.0 * (t - t0);
    }
    const double c = sc.c0_m + sc.direction * d;
    p.t_s.push_back(t);
    p.accel_z_mps2.push_back(0.0);
    double x = 0, y = 0, z = 0;
    if (sc.leave_at_s >= 0 && t >= sc.leave_at_s) {
      if (!left) {
        const GeoPoint q = point_at_chainage(road, c);
        lc.Forward(q.lat_deg, q.lon_deg, 0, leave_x, leave_y, z);
        const RoadProjection pr = NetworkProjector(test_network()).project(0, q);
        leave_az = (pr.heading_deg + (sc.direction > 0 ? 0.0 : 180.0) + 45.0) * kPi / 180;
        leave_d = d;
        left = true;
      }
      x = leave_x + (d - leave_d) * std::sin(leave_az);
      y = leave_y + (d - leave_d) * std::cos(leave_az);
      tr.on_road.push_back(false);
      tr.chainage_m.push_back(NAN);
    } else {
      const GeoPoint q = point_at_chainage(road, c);
      lc.Forward(q.lat_deg, q.lon_deg, 0, x, y, z);
      tr.on_road.push_back(true);
      tr.chainage_m.push_back(c);
    }
    const bool in_gap = t >= sc.gap_from_s && t < sc.gap_to_s;
    if (i % fix_every == 0 && !in_gap) {
      GpsFix f;
      f.sample_index = i;
      double h = 0;
      if (sc.gps_correlation_s > 0) {
        ex = phi * ex + std::sqrt(1 - phi * phi) * pos_noise(rng);
        ey = phi * ey + std::sqrt(1 - phi * phi) * pos_noise(rng);
      } else {
        ex = pos_noise(rng);
        ey = pos_noise(rng);
      }
      lc.Reverse(x + ex, y + ey, 0, f.lat_deg, f.lon_deg, h);
      f.speed_mps = std::max(0.0, sc.speed_scale * sc.speed(t) + speed_noise(rng));
      p.fixes.push_back(f);
    }
  }
  return tr;
}

struct Errors {
  double rms = 0, max = 0;
  std::size_t n = 0;
};

/// Chainage error over the span's samples that are truly on the road.
Errors span_errors(const MatchedSpan& s, const Truth& tr) {
  Errors e;
  double sum = 0;
  for (std::size_t i = s.first_sample; i <= s.last_sample; ++i) {
    if (!tr.on_road[i]) continue;
    const double err = s.chainage_m[i - s.first_sample] - tr.chainage_m[i];
    sum += err * err;
    e.max = std::max(e.max, std::abs(err));
    ++e.n;
  }
  e.rms = e.n ? std::sqrt(sum / double(e.n)) : NAN;
  return e;
}

TEST(MapMatching, ProjectionOfPointsOffTheRoad) {
  const RoadNetwork& net = test_network();
  const Road& road = net.roads()[0];
  const NetworkProjector proj(net);
  GeographicLib::LocalCartesian lc(road.vertices[0].lat_deg, road.vertices[0].lon_deg, 0.0);
  for (double c : {50.0, 700.0, 1000.0, 1900.0}) {
    const GeoPoint q = point_at_chainage(road, c);
    const RoadProjection on = proj.project(0, q);
    EXPECT_NEAR(on.chainage_m, c, 0.01);
    EXPECT_NEAR(on.lateral_m, 0.0, 0.01);
    // 10 m to the left of travel direction (heading - 90°).
    double x, y, z, h;
    lc.Forward(q.lat_deg, q.lon_deg, 0, x, y, z);
    const double az = (on.heading_deg - 90.0) * kPi / 180;
    GeoPoint l;
    lc.Reverse(x + 10 * std::sin(az), y + 10 * std::cos(az), 0, l.lat_deg, l.lon_deg, h);
    const RoadProjection off = proj.project(0, l);
    EXPECT_NEAR(off.lateral_m, 10.0, 0.02) << c;
    EXPECT_NEAR(off.chainage_m, c, 0.2) << c;  // curve: foot point moves a little
    EXPECT_TRUE(proj.nearest(l, 15.0));
    EXPECT_FALSE(proj.nearest(l, 9.0));
  }
  // Heading at the start is the spec's 30°, at the end 30° - 90° = 300°.
  EXPECT_NEAR(proj.project(0, point_at_chainage(road, 10)).heading_deg, 30.0, 0.05);
  EXPECT_NEAR(proj.project(0, point_at_chainage(road, 1990)).heading_deg, 300.0, 0.1);
}

/// Chainage RMS over 10 seeds of the 1 km forward pass at 1 Hz.
double forward_rms_over_seeds(double gps_sigma_m, double per_seed_limit_m, double* worst_out) {
  double sum2 = 0, worst = 0;
  std::size_t n = 0;
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    Scenario sc;
    sc.seed = seed;
    sc.gps_sigma_m = gps_sigma_m;
    const Truth tr = simulate(sc);
    const auto spans = match_pass(test_network(), tr.pass);
    EXPECT_EQ(spans.size(), 1u);
    if (spans.size() != 1) return NAN;
    const MatchedSpan& s = spans[0];
    EXPECT_EQ(s.road_id, "R1");
    EXPECT_TRUE(s.forward);
    EXPECT_EQ(s.first_sample, 0u);
    EXPECT_EQ(s.last_sample, tr.pass.size() - 1);
    EXPECT_EQ(s.fixes_used + s.fixes_rejected, tr.pass.fixes.size());
    EXPECT_NEAR(s.residual_rms_m, gps_sigma_m, 0.35 * gps_sigma_m);
    const Errors e = span_errors(s, tr);
    sum2 += e.rms * e.rms;
    worst = std::max(worst, e.rms);
    ++n;
    EXPECT_LE(e.rms, per_seed_limit_m) << "seed " << seed;
  }
  *worst_out = worst;
  return std::sqrt(sum2 / double(n));
}

TEST(MapMatching, ForwardPass1kmGps1Hz3m) {
  // 1 km pass (50 s at 20 ± 1 m/s), 51 fixes at 1 Hz, 3 m horizontal RMS noise. The
  // offset is fixed by the along-road noise only: its floor is sigma_axis / sqrt(51).
  double worst = 0;
  const double rms = forward_rms_over_seeds(3.0 / std::sqrt(2.0), 0.8, &worst);
  std::printf("forward 1 km, 1 Hz, 3 m 2D RMS: chainage RMS over 10 seeds %.3f m (floor %.3f), worst seed %.3f m\n", rms,
              3.0 / std::sqrt(2.0) / std::sqrt(51.0), worst);
  EXPECT_LE(rms, 0.5);
}

TEST(MapMatching, ForwardPass1kmGps1Hz3mPerAxis) {
  // Harder reading of "3 m": 3 m per axis (4.2 m 2D RMS); floor 3 / sqrt(51) = 0.42 m.
  double worst = 0;
  const double rms = forward_rms_over_seeds(3.0, 1.2, &worst);
  std::printf("forward 1 km, 1 Hz, 3 m per axis: chainage RMS over 10 seeds %.3f m (floor %.3f), worst seed %.3f m\n",
              rms, 3.0 / std::sqrt(51.0), worst);
  EXPECT_LE(rms, 0.65);
}

TEST(MapMatching, ForwardPassGps10Hz) {
  Scenario sc;
  sc.gps_hz = 10;
  sc.seed = 3;
  const Truth tr = simulate(sc);
  const auto spans = match_pass(test_network(), tr.pass);
  ASSERT_EQ(spans.size(), 1u);
  const Errors e = span_errors(spans[0], tr);
  std::printf("forward 1 km, 10 Hz, 3 m 2D RMS: chainage RMS %.3f m, max %.3f m\n", e.rms, e.max);
  EXPECT_LE(e.rms, 0.25);
}

/// RMS over the span of the chainage error's deviation from its mean over windows of
/// `window_m` of travel: the stretch of a section's profile, what a constant datum
/// offset does not explain.
double windowed_wander_rms(const MatchedSpan& s, const Truth& tr, double window_m) {
  double sum = 0;
  std::size_t n = 0;
  std::size_t i = s.first_sample;
  while (i <= s.last_sample) {
    std::size_t j = i;
    while (j <= s.last_sample && std::abs(tr.chainage_m[j] - tr.chainage_m[i]) < window_m) ++j;
    if (j > s.last_sample) break;
    double mean = 0;
    for (std::size_t k = i; k < j; ++k) mean += (s.chainage_m[k - s.first_sample] - tr.chainage_m[k]) / double(j - i);
    for (std::size_t k = i; k < j; ++k) {
      const double e = s.chainage_m[k - s.first_sample] - tr.chainage_m[k] - mean;
      sum += e * e;
      ++n;
    }
    i = j;
  }
  return n ? std::sqrt(sum / double(n)) : NAN;
}

TEST(MapMatching, CorrelatedGnssErrorIsNotFollowed) {
  // 10 Hz fixes whose error is Gauss-Markov (2.5 m per axis, tau 10 s), Doppler speed
  // 0.05 m/s: the speed integral is right to centimetres over a section, the fixes'
  // error wanders by metres within it. The chainage must keep the speed integral's
  // shape: its error's wander within 140 m windows stays at centimetres.
  double worst = 0, sum = 0;
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    Scenario sc;
    sc.gps_hz = 10;
    sc.gps_sigma_m = 2.5;
    sc.gps_correlation_s = 10;
    sc.seed = seed;
    const Truth tr = simulate(sc);
    const auto spans = match_pass(test_network(), tr.pass);
    ASSERT_EQ(spans.size(), 1u);
    const double w = windowed_wander_rms(spans[0], tr, 140.0);
    worst = std::max(worst, w);
    sum += w / 6;
  }
  std::printf("Gauss-Markov GNSS (2.5 m, 10 s, 10 Hz): chainage wander within 140 m, mean %.3f m, worst %.3f m\n", sum,
              worst);
  EXPECT_LE(worst, 0.15);
}

TEST(MapMatching, PassLeavingTheRoad) {
  Scenario sc;
  sc.duration_s = 60;
  sc.leave_at_s = 30.3;  // ~600 m on the road, then 45° off to the right
  sc.seed = 5;
  const Truth tr = simulate(sc);
  const auto spans = match_pass(test_network(), tr.pass);
  ASSERT_EQ(spans.size(), 1u);
  const MatchedSpan& s = spans[0];
  const std::size_t leave = std::size_t(sc.leave_at_s * sc.rate_hz);
  EXPECT_EQ(s.first_sample, 0u);
  // The span ends at the last fix within 15 m of the road: at most ~1.5 s after leaving
  // (45°: 15 m lateral after 21 m, ~1 s, plus GPS noise), and not before the last fix on the road.
  EXPECT_LE(s.last_sample, leave + std::size_t(1.5 * sc.rate_hz));
  EXPECT_GE(s.last_sample, leave - std::size_t(1.0 * sc.rate_hz));
  const auto m = matched_samples(spans, tr.pass.size());
  EXPECT_FALSE(m.back());
  EXPECT_TRUE(m.front());
  const Errors e = span_errors(s, tr);
  std::printf("leaving road at sample %zu: span ends at %zu (%.2f s later), on-road chainage RMS %.3f m\n", leave,
              s.last_sample, (double(s.last_sample) - double(leave)) / sc.rate_hz, e.rms);
  EXPECT_LE(e.rms, 0.7);
  EXPECT_GE(s.fixes_used, 29u);
}

TEST(MapMatching, ReversePass) {
  Scenario sc;
  sc.c0_m = 1600;
  sc.direction = -1;
  sc.seed = 11;
  const Truth tr = simulate(sc);
  const auto spans = match_pass(test_network(), tr.pass);
  ASSERT_EQ(spans.size(), 1u);
  const MatchedSpan& s = spans[0];
  EXPECT_FALSE(s.forward);
  EXPECT_EQ(s.direction(), TravelDirection::reverse);
  for (std::size_t i = 1; i < s.chainage_m.size(); ++i) ASSERT_LT(s.chainage_m[i], s.chainage_m[i - 1]);
  EXPECT_NEAR(s.chainage_m.front(), 1600.0, 1.5);
  EXPECT_NEAR(s.chainage_m.back(), tr.chainage_m.back(), 1.5);
  EXPECT_NEAR(tr.chainage_m.back(), 593.6, 0.1);  // 1006.4 m travelled in 50 s
  const Errors e = span_errors(s, tr);
  std::printf("reverse 1 km, 1 Hz, 3 m 2D RMS: chainage RMS %.3f m\n", e.rms);
  EXPECT_LE(e.rms, 0.5);
}

TEST(MapMatching, GpsGapOf8s) {
  Scenario sc;
  sc.gps_hz = 5;
  sc.gap_from_s = 21;
  sc.gap_to_s = 29;  // 8 s, ~160 m without a fix
  sc.seed = 2;
  const Truth tr = simulate(sc);
  const auto spans = match_pass(test_network(), tr.pass);
  ASSERT_EQ(spans.size(), 1u);
  const MatchedSpan& s = spans[0];
  EXPECT_EQ(s.first_sample, 0u);
  EXPECT_EQ(s.last_sample, tr.pass.size() - 1);
  double gap_max = 0;
  for (std::size_t i = std::size_t(21 * sc.rate_hz); i < std::size_t(29 * sc.rate_hz); ++i)
    gap_max = std::max(gap_max, std::abs(s.chainage_m[i] - tr.chainage_m[i]));
  const Errors e = span_errors(s, tr);
  std::printf("8 s GPS gap, 5 Hz, 3 m 2D RMS: chainage RMS %.3f m, max error inside the gap %.3f m\n", e.rms, gap_max);
  EXPECT_LE(e.rms, 0.5);
  EXPECT_LE(gap_max, 1.0);
}

TEST(MapMatching, SpeedScaleErrorFitted) {
  Scenario sc;
  sc.speed_scale = 1.02;  // speedometer reads 2 % high
  sc.gps_hz = 5;
  sc.seed = 4;
  const Truth tr = simulate(sc);
  const auto plain = match_pass(test_network(), tr.pass);
  MapMatchingOptions opt;
  opt.fit_speed_scale = true;
  const auto scaled = match_pass(test_network(), tr.pass, opt);
  ASSERT_EQ(plain.size(), 1u);
  ASSERT_EQ(scaled.size(), 1u);
  const Errors ep = span_errors(plain[0], tr), es = span_errors(scaled[0], tr);
  std::printf("2 %% speed scale error: chainage RMS %.3f m without, %.3f m with scale fit (scale %.4f)\n", ep.rms, es.rms,
              scaled[0].speed_scale);
  EXPECT_NEAR(scaled[0].speed_scale, 1 / 1.02, 0.003);
  EXPECT_LE(es.rms, 0.5);
  EXPECT_GT(ep.rms, 2.0 * es.rms);
}

TEST(MapMatching, GpsOutliersRejected) {
  Scenario sc;
  sc.seed = 9;
  Truth tr = simulate(sc);
  // Multipath: shift 4 fixes ~12 m along the road (still within 15 m lateral on a straight part).
  GeographicLib::LocalCartesian lc(53.3, -6.22, 0.0);
  for (std::size_t j : {3u, 4u, 20u, 33u}) {
    GpsFix& f = tr.pass.fixes[j];
    double x, y, z, h;
    lc.Forward(f.lat_deg, f.lon_deg, 0, x, y, z);
    lc.Reverse(x + 12 * std::sin(30 * kPi / 180), y + 12 * std::cos(30 * kPi / 180), 0, f.lat_deg, f.lon_deg, h);
  }
  const auto spans = match_pass(test_network(), tr.pass);
  ASSERT_EQ(spans.size(), 1u);
  EXPECT_GE(spans[0].fixes_rejected, 3u);
  const Errors e = span_errors(spans[0], tr);
  std::printf("4 multipath fixes: %zu rejected, chainage RMS %.3f m\n", spans[0].fixes_rejected, e.rms);
  EXPECT_LE(e.rms, 0.6);
}

// R1 (as above) and R2 starting at R1's end, 45° to the right of R1's end heading; a pass
// at 20 m/s over both, from R1 chainage 1300 m (direction +1) or back from R2 chainage
// 600 m (direction -1), 3 m GPS at 1 Hz.
struct TwoRoadPass {
  GeneratedNetwork two;
  Pass pass;
  std::vector<double> true_c;  ///< route chainage: along R1, then R1's length + R2's chainage
};

TwoRoadPass two_road_pass(int direction) {
  const Road& r1 = test_network().roads()[0];
  TwoRoadPass out{generate_road_network({smooth_curved_road_spec("R1", {53.3, -6.22}, 30.0, 2000.0, 90.0),
                                         smooth_curved_road_spec("R2", r1.vertices.back(), 300.0 + 45.0, 800.0, -30.0)}),
                  {}, {}};
  const Road& r2 = out.two.network.roads()[1];
  GeographicLib::LocalCartesian lc(53.3, -6.22, 0.0);
  std::mt19937 rng(21);
  std::normal_distribution<double> noise(0.0, 3.0 / std::sqrt(2.0)), vnoise(0.0, 0.05);
  Pass& p = out.pass;
  p.vehicle_id = "v";
  p.model = VehicleModel::sprung_mass;
  p.start_utc = "2026-12-01T10:00:00Z";
  const double rate = 200, v = 20, c0 = direction > 0 ? 1300 : r1.length_m() + 600;
  for (std::size_t i = 0; i <= 60 * 200; ++i) {
    const double t = double(i) / rate, c = c0 + direction * v * t;
    const GeoPoint q = c <= r1.length_m() ? point_at_chainage(r1, c) : point_at_chainage(r2, c - r1.length_m());
    p.t_s.push_back(t);
    p.accel_z_mps2.push_back(0);
    out.true_c.push_back(c);
    if (i % 200 == 0) {
      double x, y, z, h;
      GpsFix f;
      f.sample_index = i;
      lc.Forward(q.lat_deg, q.lon_deg, 0, x, y, z);
      lc.Reverse(x + noise(rng), y + noise(rng), 0, f.lat_deg, f.lon_deg, h);
      f.speed_mps = v + vnoise(rng);
      p.fixes.push_back(f);
    }
  }
  return out;
}

TEST(MapMatching, PassOverTwoRoads) {
  const TwoRoadPass tp = two_road_pass(+1);
  const Road& r1 = tp.two.network.roads()[0];
  const Pass& p = tp.pass;
  const auto& true_c = tp.true_c;
  const double rate = 200, v = 20, c0 = 1300;
  const auto spans = match_pass(tp.two.network, p);
  ASSERT_EQ(spans.size(), 2u);
  EXPECT_EQ(spans[0].road_id, "R1");
  EXPECT_EQ(spans[1].road_id, "R2");
  EXPECT_TRUE(spans[0].forward);
  EXPECT_TRUE(spans[1].forward);
  EXPECT_EQ(spans[0].first_sample, 0u);
  EXPECT_EQ(spans[1].last_sample, p.size() - 1);
  EXPECT_LT(spans[0].last_sample, spans[1].first_sample);
  const std::size_t junction = std::size_t((r1.length_m() - c0) / v * rate);
  EXPECT_GE(spans[0].last_sample + 200, junction);  // R1 matched up to the last fix before the junction
  EXPECT_LE(spans[1].first_sample, junction + 3 * 200);  // R2 from ~1 s after 15 m past it
  double e1 = 0, e2 = 0;
  for (std::size_t i = spans[0].first_sample; i <= spans[0].last_sample; ++i)
    e1 = std::max(e1, std::abs(spans[0].chainage_m[i - spans[0].first_sample] - true_c[i]));
  for (std::size_t i = spans[1].first_sample; i <= spans[1].last_sample; ++i)
    e2 = std::max(e2, std::abs(spans[1].chainage_m[i - spans[1].first_sample] - (true_c[i] - r1.length_m())));
  std::printf("two roads: R1 samples %zu-%zu max error %.3f m, R2 samples %zu-%zu max error %.3f m (junction %zu)\n",
              spans[0].first_sample, spans[0].last_sample, e1, spans[1].first_sample, spans[1].last_sample, e2, junction);
  EXPECT_LE(e1, 1.5);
  EXPECT_LE(e2, 1.5);
}

// Both directions over the junction: each span continued by continuation_m past its
// road's end (R1 above its length, R2 below 0, or the reverse), on the true chainage.
TEST(MapMatching, SpansContinueThroughJunction) {
  for (int direction : {+1, -1}) {
    const TwoRoadPass tp = two_road_pass(direction);
    const RoadNetwork& net = tp.two.network;
    const double l1 = net.roads()[0].length_m();
    const auto spans = match_pass(net, tp.pass);
    ASSERT_EQ(spans.size(), 2u);
    JunctionOptions jo;
    jo.continuation_m = 50.0;
    const auto joined = continue_through_junctions(net, tp.pass, spans, jo);
    ASSERT_EQ(joined.size(), 2u);
    // R1's span (first going forward, second going back) and R2's.
    const MatchedSpan& on_r1 = joined[direction > 0 ? 0 : 1];
    const MatchedSpan& on_r2 = joined[direction > 0 ? 1 : 0];
    ASSERT_EQ(on_r1.road_id, "R1");
    ASSERT_EQ(on_r2.road_id, "R2");
    // R1 continued beyond its end, R2 before its start, each by ~50 m.
    const double r1_far = direction > 0 ? on_r1.chainage_m.back() : on_r1.chainage_m.front();
    const double r2_far = direction > 0 ? on_r2.chainage_m.front() : on_r2.chainage_m.back();
    EXPECT_NEAR(r1_far, l1 + 50.0, 1.0);
    EXPECT_NEAR(r2_far, -50.0, 1.0);
    EXPECT_GT(on_r1.lead_in_samples + on_r1.run_out_samples, 400u);  // >= 2 s at 20 m/s, 200 Hz
    EXPECT_GT(on_r2.lead_in_samples + on_r2.run_out_samples, 400u);
    double e1 = 0, e2 = 0;
    for (std::size_t i = on_r1.first_sample; i <= on_r1.last_sample; ++i)
      e1 = std::max(e1, std::abs(on_r1.chainage_m[i - on_r1.first_sample] - tp.true_c[i]));
    for (std::size_t i = on_r2.first_sample; i <= on_r2.last_sample; ++i)
      e2 = std::max(e2, std::abs(on_r2.chainage_m[i - on_r2.first_sample] - (tp.true_c[i] - l1)));
    std::printf("through the junction (%s): max chainage error R1 %.3f m, R2 %.3f m\n", direction > 0 ? "fwd" : "rev",
                e1, e2);
    EXPECT_LE(e1, 1.5);
    EXPECT_LE(e2, 1.5);
    for (const MatchedSpan* s : {&on_r1, &on_r2})
      for (std::size_t i = 1; i < s->chainage_m.size(); ++i)
        ASSERT_TRUE(s->forward ? s->chainage_m[i] >= s->chainage_m[i - 1] : s->chainage_m[i] <= s->chainage_m[i - 1]);
    // Off: unchanged.
    jo.continuation_m = 0;
    const auto off = continue_through_junctions(net, tp.pass, spans, jo);
    EXPECT_EQ(off[0].chainage_m, spans[0].chainage_m);
    EXPECT_EQ(off[1].first_sample, spans[1].first_sample);
  }
}

// Roads whose ends are apart are no junction: nothing is continued.
TEST(MapMatching, NoContinuationWithoutJunction) {
  const TwoRoadPass tp = two_road_pass(+1);
  const auto spans = match_pass(tp.two.network, tp.pass);
  ASSERT_EQ(spans.size(), 2u);
  // The same pass on a network whose R2 starts ~110 m north of R1's end.
  const Road& r1 = tp.two.network.roads()[0];
  const GeneratedNetwork apart = generate_road_network(
      {smooth_curved_road_spec("R1", {53.3, -6.22}, 30.0, 2000.0, 90.0),
       smooth_curved_road_spec("R2", {r1.vertices.back().lat_deg + 0.001, r1.vertices.back().lon_deg}, 345.0, 800.0,
                               -30.0)});
  const auto joined = continue_through_junctions(apart.network, tp.pass, spans, JunctionOptions{});
  EXPECT_EQ(joined[0].last_sample, spans[0].last_sample);
  EXPECT_EQ(joined[1].first_sample, spans[1].first_sample);
  EXPECT_EQ(joined[0].run_out_samples + joined[1].lead_in_samples, 0u);
}

TEST(MapMatching, NoFixOrFarAway) {
  Scenario sc;
  Truth tr = simulate(sc);
  Pass nofix = tr.pass;
  nofix.fixes.clear();
  EXPECT_THROW(match_pass(test_network(), nofix), std::invalid_argument);
  // Every fix moved 1 km north: nothing matched.
  for (auto& f : tr.pass.fixes) f.lat_deg += 0.009;
  EXPECT_TRUE(match_pass(test_network(), tr.pass).empty());
}

}  // namespace
}  // namespace roadfleet
