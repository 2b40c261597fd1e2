#include <gtest/gtest.h>

#include <Eigen/LU>
#include <array>
#include <complex>
#include <numbers>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "roadfleet/road/iso8608.h"
#include "roadfleet/roughness/iri.h"
#include "roadfleet/signal/resample.h"

namespace roadfleet {
namespace {

struct Columns {
  std::vector<double> x, y;
};

Columns read_reference(const std::string& name) {
  const std::string path = std::string(ROADFLEET_SHARED_DIR) + "/tests/data/iri/" + name;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  Columns c;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    double a, b;
    if (!(ss >> a >> b)) throw std::runtime_error(path + ":" + std::to_string(n) + ": expected 'chainage elevation'");
    c.x.push_back(a);
    c.y.push_back(b);
  }
  return c;
}

void expect_segments(const std::vector<IriSegment>& got, const std::vector<double>& want, double start,
                     double length, double tol, const char* what) {
  ASSERT_GE(got.size(), want.size()) << what;
  double worst = 0;
  for (std::size_t i = 0; i < want.size(); ++i) {
    const double d = got[i].iri_m_per_km - want[i];
    std::printf("%s segment %zu [%.1f, %.1f] m: IRI %.5f m/km, reference %.4f, difference %+.5f\n", what, i,
                got[i].start_m, got[i].end_m, got[i].iri_m_per_km, want[i], d);
    worst = std::max(worst, std::abs(d));
    EXPECT_NEAR(got[i].start_m, start + length * static_cast<double>(i), 1e-9);
    EXPECT_NEAR(got[i].end_m, start + length * static_cast<double>(i + 1), 1e-9);
    EXPECT_NEAR(got[i].iri_m_per_km, want[i], tol) << what << " segment " << i;
  }
  std::printf("%s: max |difference| %.5f m/km\n", what, worst);
}

TEST(Iri, AstmStateTransitionAt250mm) {
  // ASTM E1926 / Sayers (1995) published ST and PR for dx = 0.25 m at 80 km/h.
  const std::array<double, 16> st{0.9966071, 0.01091514, -0.002083274, 0.0003190145,
                                  -0.5563044, 0.9438768, -0.8324718, 0.05064701,
                                  0.02153176, 0.002126763, 0.7508714, 0.008221888,
                                  3.335013, 0.3376467, -39.12762, 0.4347564};
  const std::array<double, 4> pr{0.005476107, 1.388776, 0.2275968, 35.79262};
  const QuarterCarStep s = quarter_car_step(0.25);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(s.st(r, c), st[4 * r + c], 2e-6 * std::max(1.0, std::abs(st[4 * r + c])));
    EXPECT_NEAR(s.pr(r), pr[r], 2e-6 * std::max(1.0, std::abs(pr[r])));
  }
  // A constant slope is followed exactly: no suspension motion, IRI 0.
  EXPECT_NEAR((s.st * Eigen::Vector4d(0.01, 0, 0.01, 0) + s.pr * 0.01 - Eigen::Vector4d(0.01, 0, 0.01, 0)).norm(), 0.0,
              1e-15);
}

TEST(Iri, ReferenceProfile1Segments100m) {
  const Columns p = read_reference("profile_1.txt");
  const auto seg = iri_segments(p.x, p.y, 100.0, 478.0);
  EXPECT_EQ(seg.size(), 5u);
  expect_segments(seg, {3.2985, 2.4421, 3.5551, 4.0855, 2.7079}, 478.0, 100.0, 5e-5, "profile_1 100 m");
}

TEST(Iri, ReferenceProfile1Segments20m) {
  const Columns p = read_reference("profile_1.txt");
  const auto seg = iri_segments(p.x, p.y, 20.0, 478.0);
  EXPECT_EQ(seg.size(), 27u);  // 544 m
  expect_segments(seg, {3.671, 3.943, 4.371, 2.624, 1.884}, 478.0, 20.0, 5e-4, "profile_1 20 m");
  // the same through the uniform RoadProfile overload
  RoadProfile rp{478.0, 0.25, p.y};
  const auto seg2 = iri_segments(rp, 20.0);
  ASSERT_EQ(seg2.size(), seg.size());
  for (std::size_t i = 0; i < seg.size(); ++i) EXPECT_NEAR(seg2[i].iri_m_per_km, seg[i].iri_m_per_km, 1e-9);
}

TEST(Iri, ReferenceProfile2Irregular) {
  // The published profile_2 values come out of the reference code's own smoothing
  // (per-sample mean over +-0.125 m, in place): with that option they are reproduced to
  // the 4th decimal (measured max |difference| 5e-5 m/km).
  const Columns p = read_reference("profile_2.txt");
  const std::vector<double> want{3.0161, 2.4020, 3.3279, 3.9307, 2.5232};
  IriOptions ref;
  ref.smoothing = IriSmoothing::ReferenceSampleMean;
  expect_segments(iri_segments(p.x, p.y, 100.0, 478.0, ref), want, 478.0, 100.0, 1e-4,
                  "profile_2 exact irregular, reference smoothing");
  // Exact irregular discretisation without smoothing: measured max 0.0121 m/km (0.5 %).
  IriOptions raw;
  raw.smoothing = IriSmoothing::None;
  expect_segments(iri_segments(p.x, p.y, 100.0, 478.0, raw), want, 478.0, 100.0, 0.015,
                  "profile_2 exact irregular, no smoothing");
  // Default (ASTM: 0.25 m box over the piecewise-linear profile, median interval
  // 0.24 m < 0.25 m): smoother, measured max 0.132 m/km below the reference.
  expect_segments(iri_segments(p.x, p.y, 100.0, 478.0), want, 478.0, 100.0, 0.15,
                  "profile_2 exact irregular, ASTM box");
  // Resampling first (linear, 0.25 m) then the uniform method: measured max 0.087 m/km
  // against the reference, 0.075 m/km against the unsmoothed exact irregular result.
  const auto grid = uniform_grid(478.0, 0.25, 2177);
  const auto yr = interpolate_linear(p.x, p.y, grid);
  const auto resampled = iri_segments(grid, yr, 100.0, 478.0);
  expect_segments(resampled, want, 478.0, 100.0, 0.1, "profile_2 resampled to 0.25 m");
  const auto exact = iri_segments(p.x, p.y, 100.0, 478.0, raw);
  double worst = 0;
  for (std::size_t i = 0; i < 5; ++i) worst = std::max(worst, std::abs(resampled[i].iri_m_per_km - exact[i].iri_m_per_km));
  std::printf("profile_2: resample-first vs exact irregular, max |difference| %.4f m/km\n", worst);
  EXPECT_GT(worst, 0.01);
  EXPECT_LT(worst, 0.1);
}

TEST(Iri, SineMatchesFrequencyResponse) {
  // Steady state on y = a sin(2 pi x / L): Z1 - Z3 = H(w) y', w = 2 pi v / L, with
  // H = [1 0 -1 0] (i w I - A)^-1 b, so IRI = 1000 (2 / pi) |H| a 2 pi / L.
  const QuarterCar q;
  Eigen::Matrix4cd A;
  A << 0, 1, 0, 0, -q.k2, -q.c, q.k2, q.c, 0, 0, 0, 1, q.k2 / q.mu, q.c / q.mu, -(q.k1 + q.k2) / q.mu, -q.c / q.mu;
  const Eigen::Vector4cd b(0, 0, 0, q.k1 / q.mu);
  for (double wavelength : {1.3, 2.9, 7.3, 17.1}) {
    // dx 0.01 m: the linear interpolant's fundamental is sinc^2(dx/L) ~ 1 - 2e-4 low.
    const double a = 0.002, dx = 0.01;
    const double w = 2 * std::numbers::pi * kIriSpeed_mps / wavelength;
    const Eigen::Vector4cd r = (std::complex<double>(0, w) * Eigen::Matrix4cd::Identity() - A).lu().solve(b);
    const double expected = 1000 * (2 / std::numbers::pi) * std::abs(r(0) - r(2)) * a * 2 * std::numbers::pi / wavelength;
    std::vector<double> x, y;
    for (std::size_t i = 0; i <= 50000; ++i) {
      const double xi = dx * static_cast<double>(i);
      x.push_back(xi);
      y.push_back(a * std::sin(2 * std::numbers::pi * xi / wavelength));
    }
    IriOptions raw;
    raw.smoothing = IriSmoothing::None;
    // segments of whole periods from 0 (state carried), the fourth one long after the
    // start transient (the body mode near 1.3 Hz decays as e^{-3 t})
    const double len = std::round(100.0 / wavelength) * wavelength;
    const auto all = iri_segments(x, y, len, 0.0, raw);
    ASSERT_GE(all.size(), 4u);
    const std::vector<IriSegment> seg{all[3]};
    std::printf("sine %.1f m: IRI %.5f, frequency response %.5f m/km\n", wavelength, seg[0].iri_m_per_km, expected);
    EXPECT_NEAR(seg[0].iri_m_per_km / expected, 1.0, 5e-4) << wavelength;
  }
}

TEST(Iri, ExtraPointsOnTheLinearProfileChangeOnlyTheQuadrature) {
  // Inserting points on the straight lines between samples leaves the input unchanged;
  // only the rectangle sum of |Z1 - Z3| (ASTM's sum over samples) is taken at other
  // points: measured max 0.0193 m/km (0.5 %), the quadrature sensitivity at 0.25 m.
  const Columns p = read_reference("profile_1.txt");
  Columns q;
  for (std::size_t i = 0; i + 1 < p.x.size(); ++i) {
    q.x.push_back(p.x[i]);
    q.y.push_back(p.y[i]);
    if (i % 3 == 1) {
      q.x.push_back(p.x[i] + 0.1);
      q.y.push_back(p.y[i] + 0.4 * (p.y[i + 1] - p.y[i]));
    }
  }
  q.x.push_back(p.x.back());
  q.y.push_back(p.y.back());
  IriOptions raw;
  raw.smoothing = IriSmoothing::None;
  const auto a = iri_segments(p.x, p.y, 100.0, 478.0, raw), b = iri_segments(q.x, q.y, 100.0, 478.0, raw);
  ASSERT_EQ(a.size(), b.size());
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i].iri_m_per_km - b[i].iri_m_per_km));
  std::printf("profile_1 with extra collinear points: max |IRI difference| %.5f m/km\n", worst);
  EXPECT_LT(worst, 0.03);
}

TEST(Iri, AstmKPointAverageOnFineUniformProfiles) {
  // dx = 0.05: ASTM k = 5, the same as averaging by hand then computing unsmoothed.
  const auto p = generate_iso8608_profile(Iso8608Class::B, 200.0, 0.05, 11);
  std::vector<double> ys = p.elevation_m;
  for (std::size_t i = 2; i + 2 < ys.size(); ++i) {
    double s = 0;
    for (std::size_t j = i - 2; j <= i + 2; ++j) s += p.elevation_m[j];
    ys[i] = s / 5;
  }
  ys[1] = (p.elevation_m[0] + p.elevation_m[1] + p.elevation_m[2]) / 3;
  ys[ys.size() - 2] = (p.elevation_m[ys.size() - 3] + p.elevation_m[ys.size() - 2] + p.elevation_m.back()) / 3;
  IriOptions raw;
  raw.smoothing = IriSmoothing::None;
  const auto x = p.chainages_m();
  const double by_hand = iri_m_per_km(x, ys, raw);
  const double astm = iri_m_per_km(p);
  const double unsmoothed = iri_m_per_km(p, raw);
  std::printf("class B 200 m at 0.05 m: IRI %.4f (ASTM 250 mm), %.4f unsmoothed\n", astm, unsmoothed);
  EXPECT_NEAR(astm, by_hand, 1e-12);
  EXPECT_LT(astm, unsmoothed);
  // profile_1 is at 0.25 m: ASTM smoothing is a no-op there
  const Columns r = read_reference("profile_1.txt");
  EXPECT_DOUBLE_EQ(iri_m_per_km(r.x, r.y), iri_m_per_km(r.x, r.y, raw));
}

TEST(Iri, RejectsBadInput) {
  const std::vector<double> x{0, 1, 1, 2}, y{0, 0, 0, 0};
  EXPECT_THROW(iri_segments(x, y, 1.0), std::invalid_argument);
  const std::vector<double> x2{0, 1, 2}, y2{0, 0};
  EXPECT_THROW(iri_segments(x2, y2, 1.0), std::invalid_argument);
  const std::vector<double> y3{0, 0, 0};
  EXPECT_THROW(iri_segments(x2, y3, 0.0), std::invalid_argument);
  EXPECT_THROW(iri_segments(x2, y3, 1.0, 5.0), std::invalid_argument);
  EXPECT_TRUE(iri_segments(x2, y3, 10.0).empty());  // no complete segment
  EXPECT_DOUBLE_EQ(iri_m_per_km(x2, y3), 0.0);      // flat road
}

}  // namespace
}  // namespace roadfleet
