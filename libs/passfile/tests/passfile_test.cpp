#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "roadfleet/passfile/pass_csv.h"
#include "roadfleet/passfile/pass_kinematics.h"

namespace roadfleet {
namespace {

Pass make_pass(VehicleModel model, std::size_t n = 2000, double rate_hz = 1000.0, std::uint32_t seed = 1) {
  Pass p;
  p.vehicle_id = "veh-01";
  p.model = model;
  p.start_utc = "2026-12-01T10:00:00Z";
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 0.3);
  for (std::size_t i = 0; i < n; ++i) {
    p.t_s.push_back(12.5 + double(i) / rate_hz);
    p.accel_z_mps2.push_back(g(rng) / 3.0);
    if (model == VehicleModel::half_car) p.pitch_rate_radps.push_back(g(rng) / 30.0);
    if (i % 100 == 3) p.fixes.push_back({i, 53.3 + 1e-6 * double(i) + g(rng) * 1e-5, -6.22 + g(rng) * 1e-5, 20.0 + g(rng)});
  }
  return p;
}

std::string to_csv(const Pass& p) {
  std::ostringstream out;
  write_pass_csv(out, p);
  return out.str();
}

const std::string kHeader =
    "# fleet-pass/1\n# vehicle_id=veh-01\n# model=half_car\n# start_utc=2026-12-01T10:00:00Z\n"
    "t_s,accel_z_mps2,pitch_rate_radps,lat_deg,lon_deg,speed_mps\n";
// Data rows start at line 6.
const std::string kRow0 = "0.000000,1e-2,2e-3,53.3,-6.2,20\n";
const std::string kRow1 = "0.001000,1e-2,2e-3,,,\n";
const std::string kRow2 = "0.002000,1e-2,2e-3,,,\n";

/// Parses `text`, expects a PassFormatError on `line` naming `field`, with `expect`
/// somewhere in the message. Returns the message.
std::string expect_error(const std::string& text, std::size_t line, const std::string& field,
                         const std::string& expect = "") {
  std::istringstream in(text);
  try {
    parse_pass_csv(in, "mem.csv");
  } catch (const PassFormatError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.line(), line) << what;
    EXPECT_EQ(e.field(), field) << what;
    EXPECT_EQ(e.source(), "mem.csv");
    EXPECT_NE(what.find("mem.csv:" + std::to_string(line) + ": " + field), std::string::npos) << what;
    if (!expect.empty()) EXPECT_NE(what.find(expect), std::string::npos) << what;
    return what;
  }
  ADD_FAILURE() << "no PassFormatError for:\n" << text;
  return {};
}

TEST(PassCsv, RoundTripHalfCarExact) {
  const Pass p = make_pass(VehicleModel::half_car);
  std::istringstream in(to_csv(p));
  const Pass q = parse_pass_csv(in, "mem");
  EXPECT_EQ(q.vehicle_id, p.vehicle_id);
  EXPECT_EQ(q.model, p.model);
  EXPECT_EQ(q.start_utc, p.start_utc);
  EXPECT_EQ(q.pass_id(), "veh-01@2026-12-01T10:00:00Z");
  ASSERT_EQ(q.size(), p.size());
  EXPECT_EQ(q.accel_z_mps2, p.accel_z_mps2);  // shortest round-trip: bit exact
  EXPECT_EQ(q.pitch_rate_radps, p.pitch_rate_radps);
  double max_dt = 0;
  for (std::size_t i = 0; i < p.size(); ++i) max_dt = std::max(max_dt, std::abs(q.t_s[i] - p.t_s[i]));
  EXPECT_LE(max_dt, 0.5e-6 + 1e-12);
  ASSERT_EQ(q.fixes.size(), p.fixes.size());
  for (std::size_t i = 0; i < p.fixes.size(); ++i) {
    EXPECT_EQ(q.fixes[i].sample_index, p.fixes[i].sample_index);
    EXPECT_EQ(q.fixes[i].lat_deg, p.fixes[i].lat_deg);
    EXPECT_EQ(q.fixes[i].lon_deg, p.fixes[i].lon_deg);
    EXPECT_EQ(q.fixes[i].speed_mps, p.fixes[i].speed_mps);
  }
  // Writing what was read gives the same bytes.
  EXPECT_EQ(to_csv(q), to_csv(p));
}

TEST(PassCsv, RoundTripSprungMassFileAtRateLimits) {
  for (double rate : {100.0, 3000.0, 5000.0}) {
    const Pass p = make_pass(VehicleModel::sprung_mass, 1500, rate, 7);
    const auto path = std::filesystem::temp_directory_path() / ("rf_pass_" + std::to_string(::getpid()) + ".csv");
    write_pass_csv(path, p);
    const Pass q = read_pass_csv(path);
    std::filesystem::remove(path);
    EXPECT_EQ(q.model, VehicleModel::sprung_mass);
    EXPECT_TRUE(q.pitch_rate_radps.empty());
    EXPECT_EQ(q.accel_z_mps2, p.accel_z_mps2);
    EXPECT_NEAR(nominal_sample_interval_s(q), 1.0 / rate, 1e-9) << rate;
  }
}

TEST(PassCsv, AcceptsCommentsUnknownKeysBlankLinesAndCrlf) {
  const std::string text =
      "# fleet-pass/1\r\n# vehicle_id=veh-01\r\n# a comment\r\n# firmware=1.2.3\r\n# model=half_car\r\n"
      "# start_utc=2026-12-01T10:00:00.250Z\r\nt_s,accel_z_mps2,pitch_rate_radps,lat_deg,lon_deg,speed_mps\r\n" +
      kRow0 + "\n" + kRow1 + kRow2;
  std::istringstream in(text);
  const Pass p = parse_pass_csv(in, "mem");
  EXPECT_EQ(p.size(), 3u);
  EXPECT_EQ(p.start_utc, "2026-12-01T10:00:00.250Z");
  ASSERT_EQ(p.fixes.size(), 1u);
  EXPECT_EQ(p.fixes[0].speed_mps, 20.0);
}

TEST(PassCsv, MagicAndHeaderErrors) {
  expect_error("", 1, "magic", "fleet-pass/1");
  expect_error("# fleet-pass/2\n" + kHeader.substr(15) + kRow0 + kRow1, 1, "magic", "'# fleet-pass/2'");
  expect_error("# fleet-pass/1\n# model=half_car\n# start_utc=2026-12-01T10:00:00Z\n"
               "t_s,accel_z_mps2,pitch_rate_radps,lat_deg,lon_deg,speed_mps\n" + kRow0,
               4, "vehicle_id", "missing");
  expect_error("# fleet-pass/1\n# vehicle_id=v\n# start_utc=2026-12-01T10:00:00Z\n"
               "t_s,accel_z_mps2,pitch_rate_radps,lat_deg,lon_deg,speed_mps\n" + kRow0,
               4, "model", "missing");
  expect_error("# fleet-pass/1\n# vehicle_id=v\n# model=half_car\n", 3, "start_utc", "missing");
  expect_error("# fleet-pass/1\n# vehicle_id=v\n# model=quarter_car\n", 3, "model", "'quarter_car'");
  expect_error("# fleet-pass/1\n# vehicle_id=veh 01\n", 2, "vehicle_id", "whitespace");
  expect_error("# fleet-pass/1\n# vehicle_id=a\n# vehicle_id=b\n", 3, "vehicle_id", "twice");
  for (const char* bad : {"2026-13-01T10:00:00Z", "2026-02-29T10:00:00Z", "2026-12-01 10:00:00Z",
                          "2026-12-01T10:00:00+01:00", "2026-12-01T24:00:00Z", "2026-12-01T10:00:00.Z"}) {
    expect_error(std::string("# fleet-pass/1\n# start_utc=") + bad + "\n", 2, "start_utc", "ISO 8601");
  }
  EXPECT_TRUE(is_iso8601_utc("2028-02-29T23:59:60.123456Z"));
  expect_error(kHeader.substr(0, kHeader.size() - 60) + "t_s,accel_z_mps2,pitch_rate_radps,lat_deg,lon_deg\n" + kRow0,
               5, "columns", "expected column header");
  expect_error(kHeader.substr(0, kHeader.size() - 60), 4, "columns", "end of file");
}

TEST(PassCsv, RowErrors) {
  expect_error(kHeader + kRow0 + "0.001000,1e-2,2e-3,,\n", 7, "columns", "expected 6 fields, got 5");
  expect_error(kHeader + kRow0 + "0.001000,1e-2,2e-3,,,,\n", 7, "columns", "got 7");
  expect_error(kHeader + kRow0 + "0.001000,abc,2e-3,,,\n", 7, "accel_z_mps2", "finite number, got 'abc'");
  expect_error(kHeader + kRow0 + "0.001000,1e-2x,2e-3,,,\n", 7, "accel_z_mps2", "finite number");
  expect_error(kHeader + kRow0 + "0.001000,nan,2e-3,,,\n", 7, "accel_z_mps2", "finite");
  expect_error(kHeader + kRow0 + "0.001000,inf,2e-3,,,\n", 7, "accel_z_mps2", "finite");
  expect_error(kHeader + kRow0 + "0.001000,,2e-3,,,\n", 7, "accel_z_mps2", "required");
  expect_error(kHeader + kRow0 + ",1,2e-3,,,\n", 7, "t_s", "required");
  expect_error(kHeader + kRow0 + "0.000000,1,2e-3,,,\n", 7, "t_s", "strictly increasing");
  expect_error(kHeader + kRow0 + kRow1 + "0.000500,1,2e-3,,,\n", 8, "t_s", "strictly increasing");
  expect_error(kHeader + kRow0 + "0.001000,1,,,,\n", 7, "pitch_rate_radps", "required");
  // Sample rate: one interval 1.5 ms instead of 1 ms.
  expect_error(kHeader + kRow0 + kRow1 + "0.002500,1,2e-3,,,\n" + "0.003500,1,2e-3,,,\n" + "0.004500,1,2e-3,,,\n", 8,
               "t_s", "not constant");
  // A 2 µs deviation is outside tol = 1 µs + 1e-6·dt; 1 µs (rounding of t_s) is accepted.
  const std::string r4 = "0.004000,1,2e-3,,,\n", r5 = "0.005000,1,2e-3,,,\n";
  expect_error(kHeader + kRow0 + kRow1 + kRow2 + "0.003002,1,2e-3,,,\n" + r4 + r5, 9, "t_s", "not constant");
  {
    std::istringstream in(kHeader + kRow0 + kRow1 + kRow2 + "0.003001,1,2e-3,,,\n" + r4 + r5);
    EXPECT_NO_THROW(parse_pass_csv(in, "mem"));
  }
  expect_error(kHeader + "0.0,1,2e-3,,,\n0.02,1,2e-3,,,\n", 6, "t_s", "[100 Hz, 5 kHz], got 50 Hz");
  expect_error(kHeader + "0.0,1,2e-3,,,\n0.0001,1,2e-3,,,\n", 6, "t_s", "got 10000 Hz");
  expect_error(kHeader + kRow0, 6, "t_s", "at least 2 samples");
  // GPS.
  expect_error(kHeader + kRow0 + "0.001000,1,2e-3,53.3,,20\n", 7, "lon_deg", "partial GPS fix");
  expect_error(kHeader + kRow0 + "0.001000,1,2e-3,,-6.2,20\n", 7, "lat_deg", "partial GPS fix");
  expect_error(kHeader + kRow0 + "0.001000,1,2e-3,53.3,-6.2,\n", 7, "speed_mps", "partial GPS fix");
  expect_error(kHeader + kRow0 + "0.001000,1,2e-3,93.3,-6.2,20\n", 7, "lat_deg", "[-90, 90]");
  expect_error(kHeader + kRow0 + "0.001000,1,2e-3,53.3,-186.2,20\n", 7, "lon_deg", "[-180, 180]");
  expect_error(kHeader + kRow0 + "0.001000,1,2e-3,53.3,-6.2,-0.5\n", 7, "speed_mps", ">= 0");
  expect_error(kHeader + kRow0 + "0.001000,1,2e-3,53.3,x,1\n", 7, "lon_deg", "finite number");
}

TEST(PassCsv, SprungMassPitchRate) {
  const std::string head =
      "# fleet-pass/1\n# vehicle_id=v\n# model=sprung_mass\n# start_utc=2026-12-01T10:00:00Z\n"
      "t_s,accel_z_mps2,pitch_rate_radps,lat_deg,lon_deg,speed_mps\n";
  std::istringstream ok(head + "0.000,1,,53.3,-6.2,20\n0.001,1,,,,\n");
  EXPECT_EQ(parse_pass_csv(ok, "m").size(), 2u);
  expect_error(head + "0.000,1,,,,\n0.001,1,0.01,,,\n", 7, "pitch_rate_radps", "must be empty for model sprung_mass");
}

TEST(PassCsv, WheelbaseHeaderRoundTripAndOptional) {
  // Without the header (every file written before it existed): unknown.
  Pass p = make_pass(VehicleModel::half_car, 300);
  const std::string without = to_csv(p);
  EXPECT_EQ(without.find("wheelbase_m"), std::string::npos);
  {
    std::istringstream in(without);
    EXPECT_FALSE(parse_pass_csv(in, "mem").wheelbase_m.has_value());
  }
  // With it: read back exactly, and rewritten to the same bytes.
  p.wheelbase_m = 4.6;
  const std::string with = to_csv(p);
  EXPECT_NE(with.find("\n# wheelbase_m=4.6\n"), std::string::npos) << with.substr(0, 120);
  std::istringstream in(with);
  const Pass q = parse_pass_csv(in, "mem");
  ASSERT_TRUE(q.wheelbase_m.has_value());
  EXPECT_EQ(*q.wheelbase_m, 4.6);
  EXPECT_EQ(q.accel_z_mps2, p.accel_z_mps2);
  EXPECT_EQ(to_csv(q), with);
  // An awkward double survives exactly too.
  p.wheelbase_m = 5.912345678901234;
  std::istringstream in2(to_csv(p));
  EXPECT_EQ(*parse_pass_csv(in2, "mem").wheelbase_m, 5.912345678901234);
  // Anywhere among the header lines.
  std::istringstream in3("# fleet-pass/1\n# wheelbase_m= 3.8 \n# vehicle_id=veh-01\n# model=half_car\n"
                         "# start_utc=2026-12-01T10:00:00Z\nt_s,accel_z_mps2,pitch_rate_radps,lat_deg,lon_deg,speed_mps\n" +
                         kRow0 + kRow1);
  EXPECT_EQ(*parse_pass_csv(in3, "mem").wheelbase_m, 3.8);
}

TEST(PassCsv, WheelbaseHeaderErrorsNameLineAndField) {
  const std::string head = "# fleet-pass/1\n# vehicle_id=veh-01\n# model=half_car\n";
  const std::string rest = "# start_utc=2026-12-01T10:00:00Z\n"
                           "t_s,accel_z_mps2,pitch_rate_radps,lat_deg,lon_deg,speed_mps\n" + kRow0 + kRow1;
  expect_error(head + "# wheelbase_m=abc\n" + rest, 4, "wheelbase_m", "in metres");
  expect_error(head + "# wheelbase_m=\n" + rest, 4, "wheelbase_m", "got ''");
  expect_error(head + "# wheelbase_m=4750\n" + rest, 4, "wheelbase_m", "[0.5, 30]");  // millimetres
  expect_error(head + "# wheelbase_m=-4.75\n" + rest, 4, "wheelbase_m", "in metres");
  expect_error(head + "# wheelbase_m=nan\n" + rest, 4, "wheelbase_m", "in metres");
  expect_error(head + "# wheelbase_m=4.6\n# wheelbase_m=4.6\n" + rest, 5, "wheelbase_m", "twice");
  expect_error("# fleet-pass/1\n# vehicle_id=v\n# model=sprung_mass\n# wheelbase_m=4.6\n"
               "# start_utc=2026-12-01T10:00:00Z\nt_s,accel_z_mps2,pitch_rate_radps,lat_deg,lon_deg,speed_mps\n"
               "0.000,1,,53.3,-6.2,20\n0.001,1,,,,\n",
               4, "wheelbase_m", "half_car");
  Pass p = make_pass(VehicleModel::sprung_mass, 300);
  p.wheelbase_m = 4.6;
  EXPECT_THROW(to_csv(p), std::invalid_argument);
  p = make_pass(VehicleModel::half_car, 300);
  p.wheelbase_m = 0.0;
  EXPECT_THROW(to_csv(p), std::invalid_argument);
}

TEST(PassCsv, WriterRejectsInconsistentPass) {
  Pass p = make_pass(VehicleModel::half_car, 300);
  p.pitch_rate_radps.pop_back();
  EXPECT_THROW(to_csv(p), std::invalid_argument);
  p = make_pass(VehicleModel::half_car, 300);
  p.fixes.push_back({10, 53, -6, 1});
  EXPECT_THROW(to_csv(p), std::invalid_argument);
  p = make_pass(VehicleModel::half_car, 300);
  p.start_utc = "yesterday";
  EXPECT_THROW(to_csv(p), std::invalid_argument);
}

TEST(PassDirectory, BadFileDoesNotLoseGoodOnes) {
  namespace fs = std::filesystem;
  const auto dir = fs::temp_directory_path() / ("rf_passdir_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  Pass a = make_pass(VehicleModel::half_car, 500, 1000, 1);
  Pass b = make_pass(VehicleModel::sprung_mass, 500, 500, 2);
  b.vehicle_id = "veh-02";
  write_pass_csv(dir / "a.csv", a);
  write_pass_csv(dir / "c.CSV", b);
  write_pass_csv(dir / "dup.csv", a);  // same pass_id as a.csv
  {
    std::ofstream bad(dir / "b.csv");
    bad << kHeader << kRow0 << "0.001000,oops,2e-3,,,\n";
  }
  { std::ofstream ignored(dir / "notes.txt"); ignored << "not a pass"; }
  std::vector<PassFileError> errors;
  const auto passes = read_pass_directory(dir, &errors);
  fs::remove_all(dir);
  ASSERT_EQ(passes.size(), 2u);
  EXPECT_EQ(passes[0].vehicle_id, "veh-01");
  EXPECT_EQ(passes[1].vehicle_id, "veh-02");
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0].file.filename(), "b.csv");
  EXPECT_NE(errors[0].message.find("b.csv:7: accel_z_mps2"), std::string::npos) << errors[0].message;
  EXPECT_EQ(errors[1].file.filename(), "dup.csv");
  EXPECT_NE(errors[1].message.find("repeats"), std::string::npos);
  EXPECT_THROW(read_pass_directory(dir / "missing"), std::runtime_error);
}

// A sprung-mass pass of `samples` samples at 100 Hz, no fix yet.
Pass pass_at_100_hz(int samples) {
  Pass p;
  p.vehicle_id = "v";
  p.start_utc = "2026-12-01T10:00:00Z";
  p.model = VehicleModel::sprung_mass;
  for (int i = 0; i < samples; ++i) {
    p.t_s.push_back(i * 0.01);
    p.accel_z_mps2.push_back(0);
  }
  return p;
}

TEST(PassKinematics, SpeedInterpolationAndDistance) {
  Pass p = pass_at_100_hz(1001);
  EXPECT_THROW(speed_at_samples(p), std::invalid_argument);
  p.fixes = {{100, 0, 0, 10.0}, {300, 0, 0, 20.0}, {800, 0, 0, 20.0}};
  const auto v = speed_at_samples(p);
  EXPECT_DOUBLE_EQ(v[0], 10.0);     // held before the first fix
  EXPECT_DOUBLE_EQ(v[200], 15.0);   // halfway between 10 and 20
  EXPECT_DOUBLE_EQ(v[1000], 20.0);  // held after the last
  const auto d = distance_from_speed(p);
  EXPECT_DOUBLE_EQ(d[0], 0.0);
  // 1 s at 10, 2 s ramp 10->20 (30 m), 7 s at 20: 10 + 30 + 140 = 180 m (trapezoid exact for piecewise linear).
  EXPECT_NEAR(d[1000], 180.0, 1e-9);
  EXPECT_NEAR(d[300], 40.0, 1e-9);
}

TEST(PassKinematics, SmoothSpeedBetweenOneHertzFixes) {
  // 18 + 5 sin(2 pi t / 8) m/s (accelerating at up to 3.9 m/s²), fixes every second up
  // to 39 s, samples at 100 Hz to 40 s. Distance against the exact integral: a
  // quarter of linear interpolation's error where the fixes are, and within 0.5 m after one
  // second of extrapolation (hold: ~2 m at the worst phase). Measured: 0.08 m vs 0.66 m
  // for the trapezoid of the fix speeds (linear interpolation).
  const auto speed = [](double t) { return 18.0 + 5.0 * std::sin(2 * std::numbers::pi * t / 8.0); };
  const auto distance = [](double t) { return 18.0 * t + 5.0 * 8.0 / (2 * std::numbers::pi) * (1 - std::cos(2 * std::numbers::pi * t / 8.0)); };
  Pass p = pass_at_100_hz(4001);
  for (int i = 0; i < 4000; i += 100) p.fixes.push_back({static_cast<std::size_t>(i), 0, 0, speed(i * 0.01)});
  const auto d = distance_from_speed(p);
  double worst_inside = 0;
  for (int i = 0; i <= 3900; ++i) worst_inside = std::max(worst_inside, std::abs(d[i] - distance(p.t_s[i])));
  double linear = 0, worst_linear = 0;
  for (int k = 1; k < 40; ++k) {
    linear += 0.5 * (speed(k - 1.0) + speed(k));
    worst_linear = std::max(worst_linear, std::abs(linear - distance(k)));
  }
  std::printf("  worst distance error between fixes: %.3f m (linear speed: %.3f m)\n", worst_inside, worst_linear);
  EXPECT_LT(worst_inside, 0.25 * worst_linear);
  EXPECT_LT(std::abs(d[4000] - distance(40.0)), 0.5);
  for (double v : speed_at_samples(p)) EXPECT_GE(v, 0.0);
}

}  // namespace
}  // namespace roadfleet
