// The inverse against two forward models: the Newmark forward (round-off: the inverse
// is its exact algebraic inverse) and the exact state-space model (independent physics,
// unknown moving start, drift removal, sensor noise).
#include <gtest/gtest.h>

#include <array>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "roadfleet/vehicle/reference_vehicles.h"
#include "roadfleet/inverse/band_limit.h"
#include "roadfleet/inverse/chainage_mapping.h"
#include "roadfleet/inverse/drift_removal.h"
#include "roadfleet/inverse/invert_half_car.h"
#include "roadfleet/inverse/invert_sprung_mass.h"
#include "roadfleet/inverse/noise_floor.h"
#include "roadfleet/roughness/iri.h"
#include "roadfleet/signal/band_pass.h"
#include "roadfleet/signal/resample.h"
#include "roadfleet/signal/statistics.h"
#include "roadfleet/simulation/axle_road.h"
#include "roadfleet/simulation/exact_forward.h"
#include "roadfleet/simulation/measurement_noise.h"
#include "roadfleet/simulation/newmark_forward.h"

namespace roadfleet {
namespace {

constexpr SprungMassParameters kFigure3 = kFigure3SprungMass;
constexpr HalfCarParameters kTable1 = kTable1HalfCar;

// Smooth class-A-like random road: cosines with random phases and ISO 8608 amplitudes
// (Gd(n) = 16e-6 (n / 0.1)^-2 m^3), 0.02-2 cycles/m. Test-local so this file does not
// depend on the road library it is used to validate against.
struct TestRoad {
  std::vector<double> n, amp, phase;
  explicit TestRoad(std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0, 2 * std::numbers::pi);
    const double dn = 0.005;
    for (double f = 0.02; f <= 2.0; f += dn) {
      n.push_back(f);
      amp.push_back(std::sqrt(2 * 16e-6 * std::pow(f / 0.1, -2.0) * dn));
      phase.push_back(u(rng));
    }
  }
  double operator()(double x) const {
    double s = 0;
    for (std::size_t k = 0; k < n.size(); ++k) s += amp[k] * std::cos(2 * std::numbers::pi * n[k] * x + phase[k]);
    return s;
  }
};

double relative_error(std::span<const double> est, std::span<const double> truth, std::size_t from = 0) {
  double e = 0, t = 0;
  for (std::size_t i = from; i < est.size(); ++i) e += (est[i] - truth[i]) * (est[i] - truth[i]), t += truth[i] * truth[i];
  return std::sqrt(e / t);
}

TEST(InverseRoundOff, SprungMassFigure3) {
  const TestRoad road(1);
  const double dt = 0.001, speed = 20;
  const auto c = chainage_from_speed(std::vector<double>(5000, speed), dt, 0.0);
  const auto in = road_under_axles(road, c, 0.0);
  const auto resp = simulate_sprung_mass_newmark(kFigure3, in.axle1_m, dt, NewmarkConstants{}, in.axle1_m[0]);
  InverseOptions exact;
  exact.newmark = NewmarkConstants{};  // the forward model's (the paper's)
  exact.detrend_body_motion = false;
  exact.settle_time_s = 0;
  const auto r = invert_sprung_mass(kFigure3, resp.a_mps2, dt, exact, {in.axle1_m[0], 0.0, 0.0, 0.0});
  const double err = relative_error(r, in.axle1_m);
  std::printf("sprung mass round-off relative error %.2e\n", err);
  EXPECT_LE(err, 1e-9);
}

TEST(InverseRoundOff, HalfCarTable1BothAxles) {
  const TestRoad road(2);
  const double dt = 0.001, speed = 20;
  const auto c = chainage_from_speed(std::vector<double>(5000, speed), dt, 10.0);
  const auto in = road_under_axles(road, c, kTable1.wheelbase_m());
  const HalfCarState s0 = half_car_static_state(kTable1, in.axle1_m[0], in.axle2_m[0]);
  const auto resp = simulate_half_car_newmark(kTable1, in.axle1_m, in.axle2_m, dt, NewmarkConstants{}, s0);
  HalfCarInitialState init;
  init.body = {s0.x[0], 0.0, s0.x[1], 0.0};
  init.axle1 = {s0.x[2], 0.0, 0.0};
  init.axle2 = {s0.x[3], 0.0, 0.0};
  InverseOptions exact;
  exact.newmark = NewmarkConstants{};  // the forward model's (the paper's)
  exact.detrend_body_motion = false;
  exact.settle_time_s = 0;
  const auto r = invert_half_car(kTable1, resp.body_accel_mps2(), resp.pitch_rate_radps(), dt, exact, &init);
  const double e1 = relative_error(r.axle1_m, in.axle1_m), e2 = relative_error(r.axle2_m, in.axle2_m);
  std::printf("half-car round-off relative error: axle 1 %.2e, axle 2 %.2e\n", e1, e2);
  EXPECT_LE(e1, 1e-9);
  EXPECT_LE(e2, 1e-9);
}

// A recording of the exact model that starts mid-road with the vehicle moving. The
// exact model runs at dt/4 and is decimated, so nothing of Newmark is in the data.
struct ExactPass {
  double dt = 0.001;
  std::vector<double> accel, pitch_rate, chainage;
};

ExactPass record_exact(const TestRoad& road, const HalfCarParameters* hc, const SprungMassParameters* sm,
                       std::size_t samples, std::size_t skip, double speed) {
  const int sub = 4;
  const double dt = 0.001, dtf = dt / sub;
  const std::size_t nf = (samples + skip) * sub;
  std::vector<double> v(nf);
  for (std::size_t i = 0; i < nf; ++i) v[i] = speed * (1.0 + 0.1 * std::sin(2 * std::numbers::pi * i * dtf / 7.0));
  const auto c = chainage_from_speed(v, dtf, 0.0);
  ExactPass p;
  if (hc) {
    const auto in = road_under_axles(road, c, hc->wheelbase_m());
    const auto resp = simulate_half_car_exact(*hc, in.axle1_m, in.axle2_m, dtf);
    for (std::size_t i = skip; i < samples + skip; ++i) {
      p.accel.push_back(resp.body_accel_mps2()[i * sub]);
      p.pitch_rate.push_back(resp.pitch_rate_radps()[i * sub]);
      p.chainage.push_back(c[i * sub]);
    }
  } else {
    const auto in = road_under_axles(road, c, 0.0);
    const auto resp = simulate_sprung_mass_exact(*sm, in.axle1_m, dtf);
    for (std::size_t i = skip; i < samples + skip; ++i) {
      p.accel.push_back(resp.a_mps2[i * sub]);
      p.chainage.push_back(c[i * sub]);
    }
  }
  return p;
}

struct Accuracy {
  double band_error, correlation, iri_error;  ///< iri_error relative, |IRI(est) - IRI(true)| / IRI(true)
};

// Profile per sample -> 0.05 m grid over the interior -> drift removal -> band error
// against the truth through the same drift removal: what no inverse can know (the
// polynomial of the unknown start and sensor bias, wavelengths past the 100 m cut-off)
// leaks into 0.5-30 m on a 120 m pass (3-4 % of band error on these roads, seeds 7-9,
// with the inverse itself at 0.7 %) and is the evaluation's, not the inverse's. The IRI
// is against the true road.
Accuracy accuracy_on_grid(const TestRoad& road, std::span<const double> chainage, std::span<const double> profile,
                          double margin_m = 10.0) {
  const double spacing = 0.05;
  const double start = std::ceil(chainage.front() / spacing) * spacing;
  const std::size_t count = static_cast<std::size_t>((chainage.back() - start) / spacing);
  const auto grid = uniform_grid(start, spacing, count);
  const auto resampled = resample_on_chainage(chainage, profile, grid);
  const auto est = remove_drift(resampled, spacing);
  std::vector<double> truth(count), truth_where_estimated(count);
  for (std::size_t i = 0; i < count; ++i) {
    truth[i] = road(grid[i]);
    truth_where_estimated[i] = std::isfinite(resampled[i]) ? truth[i] : NAN;  // same run as the estimate
  }
  const auto truth_drift_removed = remove_drift(truth_where_estimated, spacing);
  const auto m = static_cast<std::ptrdiff_t>(margin_m / spacing);
  const auto interior = [&](const std::vector<double>& v) { return std::span<const double>(v).subspan(m, count - 2 * m); };
  const auto e = interior(est), t = interior(truth), td = interior(truth_drift_removed);
  const auto g = std::span<const double>(grid).subspan(m, count - 2 * m);
  const double iri_true = iri_m_per_km(g, t), iri_est = iri_m_per_km(g, e);
  return {band_error(e, td, spacing), band_correlation(e, td, spacing), std::abs(iri_est - iri_true) / iri_true};
}

TEST(InverseVsExactModel, SprungMassUnknownMovingStartWithBias) {
  const TestRoad road(3);
  auto pass = record_exact(road, nullptr, &kFigure3, 6000, 2000, 20.0);
  for (double& a : pass.accel) a += 0.05;  // accelerometer bias, m/s^2
  const auto r = invert_sprung_mass(kFigure3, pass.accel, pass.dt);
  const auto acc = accuracy_on_grid(road, pass.chainage, r);
  std::printf("sprung mass vs exact model, moving start, 0.05 m/s2 bias: band error %.4f, correlation %.5f, IRI error %.4f\n",
              acc.band_error, acc.correlation, acc.iri_error);
  EXPECT_LE(acc.band_error, 0.05);
  EXPECT_LE(acc.iri_error, 0.02);
}

TEST(InverseVsExactModel, HalfCarUnknownMovingStartBothAxles) {
  const TestRoad road(4);
  const auto pass = record_exact(road, &kTable1, nullptr, 6000, 2000, 20.0);
  const auto r = invert_half_car(kTable1, pass.accel, pass.pitch_rate, pass.dt);
  const auto a1 = accuracy_on_grid(road, pass.chainage, r.axle1_m);
  const auto a2 = accuracy_on_grid(road, rear_axle_chainage(pass.chainage, kTable1.wheelbase_m(), +1), r.axle2_m);
  std::printf("half-car vs exact model, moving start: band error axle 1 %.4f, axle 2 %.4f; IRI error %.4f, %.4f\n",
              a1.band_error, a2.band_error, a1.iri_error, a2.iri_error);
  EXPECT_LE(a1.band_error, 0.05);
  EXPECT_LE(a2.band_error, 0.05);
  EXPECT_LE(a1.iri_error, 0.01);
  EXPECT_LE(a2.iri_error, 0.01);
}

TEST(InverseVsExactModel, HalfCarAtSnr100NeedsBandLimit) {
  const TestRoad road(5);
  const auto pass = record_exact(road, &kTable1, nullptr, 6000, 2000, 20.0);
  std::mt19937_64 rng(11);
  const auto accel = add_measurement_noise(pass.accel, 100.0, rng);
  const auto rate = add_measurement_noise(pass.pitch_rate, 100.0, rng);
  const auto rear = rear_axle_chainage(pass.chainage, kTable1.wheelbase_m(), +1);
  const auto raw = invert_half_car(kTable1, accel, rate, pass.dt);
  const double e_raw = accuracy_on_grid(road, pass.chainage, raw.axle1_m).band_error;
  std::printf("half-car SNR 100, no band limit: band error %.1f\n", e_raw);
  double e_chosen = INFINITY;
  for (double shortest : {0.3, 0.5, 1.0, 2.0}) {
    InverseOptions opt;
    opt.band_limit_cutoff_hz = band_limit_cutoff_hz(22.0, shortest);
    const auto r = invert_half_car(kTable1, accel, rate, pass.dt, opt);
    const auto a1 = accuracy_on_grid(road, pass.chainage, r.axle1_m), a2 = accuracy_on_grid(road, rear, r.axle2_m);
    std::printf("  band limit %5.1f Hz (%.1f m at 22 m/s): band error axle 1 %.3f, axle 2 %.3f; correlation %.3f %.3f; "
                "IRI error %.3f %.3f\n",
                opt.band_limit_cutoff_hz, shortest, a1.band_error, a2.band_error, a1.correlation, a2.correlation,
                a1.iri_error, a2.iri_error);
    if (shortest == 1.0) e_chosen = a1.band_error;
  }
  EXPECT_GT(e_raw, 20 * e_chosen);
  EXPECT_LE(e_chosen, 0.5);
}

TEST(InverseVsExactModel, SprungMassAtSnr100) {
  const TestRoad road(6);
  const auto pass = record_exact(road, nullptr, &kFigure3, 6000, 2000, 20.0);
  std::mt19937_64 rng(12);
  const auto accel = add_measurement_noise(pass.accel, 100.0, rng);
  InverseOptions opt;
  opt.band_limit_cutoff_hz = band_limit_cutoff_hz(22.0);
  const auto acc = accuracy_on_grid(road, pass.chainage, invert_sprung_mass(kFigure3, accel, pass.dt, opt));
  std::printf("sprung mass SNR 100 with band limit: band error %.4f, IRI error %.4f\n", acc.band_error, acc.iri_error);
  EXPECT_LE(acc.band_error, 0.25);
}

// fleetctl invert's default band limit (noise_floor.h): from the pass's own noise floor.
TEST(InverseVsExactModel, BandLimitFromTheNoiseFloorKeepsWhatIsClean) {
  const TestRoad road(7);
  const auto pass = record_exact(road, &kTable1, nullptr, 6000, 2000, 20.0);
  for (const double snr : {double(INFINITY), 1000.0, 100.0, 10.0}) {
    std::mt19937_64 rng(13);
    const auto accel = std::isfinite(snr) ? add_measurement_noise(pass.accel, snr, rng) : pass.accel;
    const auto rate = std::isfinite(snr) ? add_measurement_noise(pass.pitch_rate, snr, rng) : pass.pitch_rate;
    const std::array<std::span<const double>, 2> signals{accel, rate};
    const CleanBand clean = clean_shortest_wavelength(signals, pass.dt, 20.0);
    const auto error_at = [&](double shortest) {
      InverseOptions opt;
      opt.band_limit_cutoff_hz = shortest > 0 ? band_limit_cutoff_hz(22.0, shortest) : 0.0;
      return accuracy_on_grid(road, pass.chainage, invert_half_car(kTable1, accel, rate, pass.dt, opt).axle1_m).band_error;
    };
    double best = INFINITY;
    std::printf("SNR %g: chosen %.1f m (band SNR %.1f); band error (0.5-30 m) by shortest wavelength:", snr,
                clean.shortest_wavelength_m, clean.band_snr);
    for (const double w : kShortestWavelengthCandidates_m) {
      const double e = error_at(w);
      best = std::min(best, e);
      std::printf(" %.1f m %.4f;", w, e);
    }
    const double chosen = error_at(clean.shortest_wavelength_m), unfiltered = error_at(0.0);
    std::printf(" chosen %.4f; no band limit %.4f\n", chosen, unfiltered);
    if (!std::isfinite(snr)) {
      // Clean data keep 0.5-1 m: the error is the inverse's own (no band limit at all),
      // within 1 % (issue 12), where the fixed 1 m default loses that band.
      EXPECT_TRUE(clean.measured);
      EXPECT_LE(chosen, 0.01);
      EXPECT_EQ(clean.shortest_wavelength_m, kShortestWavelengthCandidates_m.front());
      EXPECT_LE(chosen, 1.05 * unfiltered);
      EXPECT_GT(error_at(kShortestWavelength_m), 2.5 * chosen);
    }
    EXPECT_LE(chosen, 1.25 * best) << "SNR " << snr;
  }
}

TEST(Inverse, RejectsMismatchedInput) {
  const std::vector<double> a(10, 0.0), w(9, 0.0);
  EXPECT_THROW(invert_half_car(kTable1, a, w, 0.001), std::invalid_argument);
  auto bad = kTable1;
  bad.ms_kg = 0;
  EXPECT_THROW(invert_half_car(bad, a, a, 0.001), std::invalid_argument);
}


TEST(DriftRemoval, EachIsRemoveDriftOfEachBitForBit) {
  // The IRI bootstrap's use: many profiles of one grid, NaN-padded alike or not.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0, 1e-3);
  std::vector<std::vector<double>> profiles;
  for (int k = 0; k < 11; ++k) {
    std::vector<double> p(2801);
    for (std::size_t j = 0; j < p.size(); ++j) p[j] = 1e-4 * static_cast<double>(j) + noise(rng);
    if (k % 3 == 1) std::fill(p.begin(), p.begin() + 40, NAN);
    if (k == 7) std::fill(p.begin() + 5, p.end(), NAN);  // too short a run: all NaN
    profiles.push_back(p);
  }
  const auto each = remove_drift_each(profiles, 0.05, 100.0);
  ASSERT_EQ(each.size(), profiles.size());
  for (std::size_t k = 0; k < profiles.size(); ++k) {
    const auto one = remove_drift(profiles[k], 0.05, 100.0);
    ASSERT_EQ(each[k].size(), one.size());
    for (std::size_t j = 0; j < one.size(); ++j)
      ASSERT_TRUE(std::isnan(one[j]) ? std::isnan(each[k][j]) : each[k][j] == one[j]) << k << " " << j;
  }
  std::vector<std::vector<double>> gap = {profiles[0]};
  gap[0][100] = NAN;
  EXPECT_THROW(remove_drift_each(gap, 0.05, 100.0), std::invalid_argument);
}

}  // namespace
}  // namespace roadfleet
