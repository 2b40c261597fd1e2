#include "roadfleet/passfile/pass_csv.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <istream>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <string_view>

namespace roadfleet {

PassFormatError::PassFormatError(std::string source, std::size_t line, std::string field, const std::string& message)
    : std::runtime_error(source + ":" + std::to_string(line) + ": " + field + ": " + message),
      source_(std::move(source)),
      line_(line),
      field_(std::move(field)) {}

namespace {

constexpr std::array<const char*, 6> kColumns{"t_s", "accel_z_mps2", "pitch_rate_radps", "lat_deg", "lon_deg", "speed_mps"};
constexpr double kMinRate_Hz = 100.0;
constexpr double kMaxRate_Hz = 5000.0;
constexpr double kRateLimitTolerance = 1e-3;
constexpr double kTimeQuantum_s = 1e-6;    // writer's rounding of t_s
constexpr double kIntervalRelTolerance = 1e-6;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '\n')) s.remove_suffix(1);
  return s;
}

std::string quote(std::string_view s) {
  std::string out = "'";
  out.append(s.substr(0, 60));
  if (s.size() > 60) out += "...";
  return out + "'";
}

std::optional<double> parse_number(std::string_view s) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return std::nullopt;
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::vector<std::string_view> split_commas(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t pos = line.find(',', start);
    if (pos == std::string_view::npos) {
      out.push_back(line.substr(start));
      return out;
    }
    out.push_back(line.substr(start, pos - start));
    start = pos + 1;
  }
}

bool valid_vehicle_id(std::string_view id) {
  if (id.empty()) return false;
  return std::none_of(id.begin(), id.end(), [](char c) {
    return c == ',' || c == '@' || static_cast<unsigned char>(c) <= ' ' || c == 0x7f;
  });
}

int digits(std::string_view s, std::size_t pos, std::size_t n, bool& ok) {
  int v = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const char c = pos + i < s.size() ? s[pos + i] : '\0';
    if (c < '0' || c > '9') {
      ok = false;
      return 0;
    }
    v = v * 10 + (c - '0');
  }
  return v;
}

}  // namespace

bool is_iso8601_utc(const std::string& str) {
  const std::string_view s(str);
  // YYYY-MM-DDTHH:MM:SS[.f+]Z
  if (s.size() < 20 || s[4] != '-' || s[7] != '-' || s[10] != 'T' || s[13] != ':' || s[16] != ':' || s.back() != 'Z')
    return false;
  bool ok = true;
  const int year = digits(s, 0, 4, ok), month = digits(s, 5, 2, ok), day = digits(s, 8, 2, ok);
  const int hour = digits(s, 11, 2, ok), minute = digits(s, 14, 2, ok), second = digits(s, 17, 2, ok);
  if (!ok) return false;
  if (s.size() > 20) {
    if (s[19] != '.' || s.size() < 22) return false;
    for (std::size_t i = 20; i + 1 < s.size(); ++i)
      if (s[i] < '0' || s[i] > '9') return false;
  }
  if (month < 1 || month > 12 || hour > 23 || minute > 59 || second > 60) return false;
  static constexpr int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
  const int max_day = kDays[month - 1] + (month == 2 && leap ? 1 : 0);
  return day >= 1 && day <= max_day;
}

Pass parse_pass_csv(std::istream& in, const std::string& source) {
  Pass pass;
  std::string raw;
  std::size_t line_no = 0;
  auto fail = [&](std::size_t line, const std::string& field, const std::string& msg) -> PassFormatError {
    return PassFormatError(source, line, field, msg);
  };

  // Magic line.
  if (!std::getline(in, raw)) throw fail(1, "magic", "expected '# fleet-pass/1', got an empty file");
  ++line_no;
  {
    std::string_view l = trim(raw);
    if (l.size() >= 3 && static_cast<unsigned char>(l[0]) == 0xEF && static_cast<unsigned char>(l[1]) == 0xBB &&
        static_cast<unsigned char>(l[2]) == 0xBF)
      l.remove_prefix(3);  // UTF-8 BOM
    if (l != kPassCsvMagic) throw fail(1, "magic", "expected '# fleet-pass/1' as the first line, got " + quote(l));
  }

  // Header lines up to the column header.
  bool have_vehicle = false, have_model = false, have_start = false, have_columns = false, have_wheelbase = false;
  std::size_t wheelbase_line = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string_view l = trim(raw);
    if (l.empty()) continue;
    if (l.front() != '#') {
      if (!have_vehicle) throw fail(line_no, "vehicle_id", "header line '# vehicle_id=...' is missing");
      if (!have_model) throw fail(line_no, "model", "header line '# model=...' is missing");
      if (!have_start) throw fail(line_no, "start_utc", "header line '# start_utc=...' is missing");
      if (l != kPassCsvColumns)
        throw fail(line_no, "columns", std::string("expected column header '") + kPassCsvColumns + "', got " + quote(l));
      have_columns = true;
      break;
    }
    const std::string_view body = trim(l.substr(1));
    const std::size_t eq = body.find('=');
    if (eq == std::string_view::npos) continue;  // comment
    const std::string key(trim(body.substr(0, eq)));
    const std::string value(trim(body.substr(eq + 1)));
    auto once = [&](bool& seen) {
      if (seen) throw fail(line_no, key, "header key given twice");
      seen = true;
    };
    if (key == "vehicle_id") {
      once(have_vehicle);
      if (!valid_vehicle_id(value))
        throw fail(line_no, key, "expected a non-empty id without whitespace, ',' or '@', got " + quote(value));
      pass.vehicle_id = value;
    } else if (key == "model") {
      once(have_model);
      const auto m = parse_vehicle_model(value);
      if (!m) throw fail(line_no, key, "expected half_car or sprung_mass, got " + quote(value));
      pass.model = *m;
    } else if (key == "start_utc") {
      once(have_start);
      if (!is_iso8601_utc(value))
        throw fail(line_no, key, "expected ISO 8601 UTC like 2026-12-01T10:00:00Z, got " + quote(value));
      pass.start_utc = value;
    } else if (key == "wheelbase_m") {
      once(have_wheelbase);
      const auto w = parse_number(value);
      if (!w || *w < kMinPassWheelbase_m || *w > kMaxPassWheelbase_m) {
        std::ostringstream msg;
        msg << "expected the wheelbase in metres, a number in [" << kMinPassWheelbase_m << ", " << kMaxPassWheelbase_m
            << "], got " << quote(value);
        throw fail(line_no, key, msg.str());
      }
      pass.wheelbase_m = *w;
      wheelbase_line = line_no;
    }
    // Unknown keys are ignored.
  }
  if (!have_columns) {
    if (!have_vehicle) throw fail(line_no, "vehicle_id", "header line '# vehicle_id=...' is missing");
    if (!have_model) throw fail(line_no, "model", "header line '# model=...' is missing");
    if (!have_start) throw fail(line_no, "start_utc", "header line '# start_utc=...' is missing");
    throw fail(line_no, "columns", std::string("expected column header '") + kPassCsvColumns + "', got end of file");
  }

  const bool half_car = pass.model == VehicleModel::half_car;
  if (have_wheelbase && !half_car)
    throw fail(wheelbase_line, "wheelbase_m", "only meaningful for model half_car, the pass is sprung_mass");
  std::vector<std::size_t> sample_line;  // for interval errors
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string_view l = trim(raw);
    if (l.empty()) continue;
    const auto f = split_commas(l);
    if (f.size() != kColumns.size())
      throw fail(line_no, "columns",
                 "expected " + std::to_string(kColumns.size()) + " fields, got " + std::to_string(f.size()));
    auto number = [&](std::size_t col) -> std::optional<double> {
      if (trim(f[col]).empty()) return std::nullopt;
      const auto v = parse_number(f[col]);
      if (!v) throw fail(line_no, kColumns[col], "expected a finite number, got " + quote(f[col]));
      return v;
    };
    const auto t = number(0);
    if (!t) throw fail(line_no, "t_s", "is required on every row, got an empty field");
    if (!pass.t_s.empty() && !(*t > pass.t_s.back()))
      throw fail(line_no, "t_s", "must be strictly increasing: " + quote(f[0]) + " after previous sample");
    const auto a = number(1);
    if (!a) throw fail(line_no, "accel_z_mps2", "is required on every row, got an empty field");
    const auto q = number(2);
    if (half_car && !q) throw fail(line_no, "pitch_rate_radps", "is required on every row for model half_car");
    if (!half_car && q) throw fail(line_no, "pitch_rate_radps", "must be empty for model sprung_mass, got " + quote(f[2]));
    const auto lat = number(3), lon = number(4), v = number(5);
    const int n_gps = int(lat.has_value()) + int(lon.has_value()) + int(v.has_value());
    if (n_gps != 0 && n_gps != 3) {
      const char* missing = !lat ? "lat_deg" : !lon ? "lon_deg" : "speed_mps";
      throw fail(line_no, missing, "partial GPS fix: lat_deg, lon_deg and speed_mps must be all present or all empty");
    }
    if (n_gps == 3) {
      if (*lat < -90.0 || *lat > 90.0) throw fail(line_no, "lat_deg", "expected a latitude in [-90, 90], got " + quote(f[3]));
      if (*lon < -180.0 || *lon > 180.0)
        throw fail(line_no, "lon_deg", "expected a longitude in [-180, 180], got " + quote(f[4]));
      if (*v < 0.0) throw fail(line_no, "speed_mps", "expected a speed >= 0, got " + quote(f[5]));
      pass.fixes.push_back({pass.t_s.size(), *lat, *lon, *v});
    }
    pass.t_s.push_back(*t);
    pass.accel_z_mps2.push_back(*a);
    if (half_car) pass.pitch_rate_radps.push_back(*q);
    sample_line.push_back(line_no);
  }

  const std::size_t n = pass.t_s.size();
  if (n < 2) throw fail(line_no, "t_s", "expected at least 2 samples, got " + std::to_string(n));
  const double dt = (pass.t_s.back() - pass.t_s.front()) / double(n - 1);
  const double rate = 1.0 / dt;
  if (rate < kMinRate_Hz * (1 - kRateLimitTolerance) || rate > kMaxRate_Hz * (1 + kRateLimitTolerance)) {
    std::ostringstream msg;
    msg << "expected a sample rate in [100 Hz, 5 kHz], got " << rate << " Hz";
    throw fail(sample_line.front(), "t_s", msg.str());
  }
  // Intervals are checked against their median so the message points at the faulty row.
  std::vector<double> intervals(n - 1);
  for (std::size_t i = 1; i < n; ++i) intervals[i - 1] = pass.t_s[i] - pass.t_s[i - 1];
  std::nth_element(intervals.begin(), intervals.begin() + intervals.size() / 2, intervals.end());
  const double median = intervals[intervals.size() / 2];
  const double tol = kTimeQuantum_s + kIntervalRelTolerance * dt + 1e-12;
  for (std::size_t i = 1; i < n; ++i) {
    const double interval = pass.t_s[i] - pass.t_s[i - 1];
    if (std::abs(interval - median) > tol) {
      std::ostringstream msg;
      msg.precision(9);
      msg << "sample rate not constant: interval " << interval << " s, expected " << median << " s ± " << tol << " s";
      throw fail(sample_line[i], "t_s", msg.str());
    }
  }
  return pass;
}

Pass read_pass_csv(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw PassFormatError(path.string(), 0, "file", "cannot be opened for reading");
  return parse_pass_csv(in, path.string());
}

namespace {

void append_shortest(std::string& out, double v, std::chars_format fmt) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, fmt);
  out.append(buf, r.ptr);
}

void check_writable(const Pass& p) {
  const std::size_t n = p.t_s.size();
  auto bad = [&](const std::string& msg) { throw std::invalid_argument("write_pass_csv " + p.pass_id() + ": " + msg); };
  if (!valid_vehicle_id(p.vehicle_id)) bad("vehicle_id '" + p.vehicle_id + "' is empty or has whitespace, ',' or '@'");
  if (!is_iso8601_utc(p.start_utc)) bad("start_utc '" + p.start_utc + "' is not ISO 8601 UTC");
  if (p.accel_z_mps2.size() != n) bad("accel_z_mps2 has " + std::to_string(p.accel_z_mps2.size()) + " values for " +
                                      std::to_string(n) + " samples");
  const std::size_t want_q = p.model == VehicleModel::half_car ? n : 0;
  if (p.pitch_rate_radps.size() != want_q)
    bad("pitch_rate_radps has " + std::to_string(p.pitch_rate_radps.size()) + " values, expected " +
        std::to_string(want_q) + " for " + std::string(to_string(p.model)));
  for (std::size_t i = 0; i < p.fixes.size(); ++i) {
    if (p.fixes[i].sample_index >= n) bad("fix " + std::to_string(i) + " refers to sample beyond the end");
    if (i > 0 && p.fixes[i].sample_index <= p.fixes[i - 1].sample_index)
      bad("fix " + std::to_string(i) + " sample_index not increasing");
  }
  if (p.wheelbase_m) {
    if (p.model != VehicleModel::half_car) bad("wheelbase_m given for a sprung_mass pass");
    if (!(*p.wheelbase_m >= kMinPassWheelbase_m && *p.wheelbase_m <= kMaxPassWheelbase_m))
      bad("wheelbase_m " + std::to_string(*p.wheelbase_m) + " outside [" + std::to_string(kMinPassWheelbase_m) + ", " +
          std::to_string(kMaxPassWheelbase_m) + "] m");
  }
}

}  // namespace

void write_pass_csv(std::ostream& out, const Pass& p) {
  check_writable(p);
  out << kPassCsvMagic << "\n# vehicle_id=" << p.vehicle_id << "\n# model=" << to_string(p.model);
  if (p.wheelbase_m) {
    std::string w;
    append_shortest(w, *p.wheelbase_m, std::chars_format::general);
    out << "\n# wheelbase_m=" << w;
  }
  out << "\n# start_utc=" << p.start_utc << "\n" << kPassCsvColumns << "\n";
  const bool half_car = p.model == VehicleModel::half_car;
  std::string line;
  std::size_t next_fix = 0;
  for (std::size_t i = 0; i < p.t_s.size(); ++i) {
    line.clear();
    char tbuf[48];
    const int len = std::snprintf(tbuf, sizeof tbuf, "%.6f", p.t_s[i]);
    line.append(tbuf, std::size_t(len));
    line += ',';
    append_shortest(line, p.accel_z_mps2[i], std::chars_format::scientific);
    line += ',';
    if (half_car) append_shortest(line, p.pitch_rate_radps[i], std::chars_format::scientific);
    if (next_fix < p.fixes.size() && p.fixes[next_fix].sample_index == i) {
      const GpsFix& f = p.fixes[next_fix++];
      line += ',';
      append_shortest(line, f.lat_deg, std::chars_format::fixed);
      line += ',';
      append_shortest(line, f.lon_deg, std::chars_format::fixed);
      line += ',';
      append_shortest(line, f.speed_mps, std::chars_format::general);
    } else {
      line += ",,,";
    }
    line += '\n';
    out << line;
  }
  if (!out) throw std::runtime_error("write_pass_csv " + p.pass_id() + ": write failed");
}

void write_pass_csv(const std::filesystem::path& path, const Pass& pass) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path.string() + ": cannot be opened for writing");
  write_pass_csv(out, pass);
  out.flush();
  if (!out) throw std::runtime_error(path.string() + ": write failed");
}

std::vector<Pass> read_pass_directory(const std::filesystem::path& dir, std::vector<PassFileError>* errors_out) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw std::runtime_error(dir.string() + ": not a readable directory");
  std::vector<fs::path> files;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code ec2;
    if (!it->is_regular_file(ec2)) continue;
    std::string ext = it->path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == ".csv") files.push_back(it->path());
  }
  if (ec) throw std::runtime_error(dir.string() + ": cannot list directory: " + ec.message());
  std::sort(files.begin(), files.end());
  std::vector<Pass> passes;
  std::set<std::string> ids;
  for (const auto& f : files) {
    try {
      Pass p = read_pass_csv(f);
      if (!ids.insert(p.pass_id()).second) {
        if (errors_out) errors_out->push_back({f, f.string() + ": pass_id " + p.pass_id() + " repeats an earlier file"});
        continue;
      }
      passes.push_back(std::move(p));
    } catch (const std::exception& e) {
      if (errors_out) errors_out->push_back({f, e.what()});
    }
  }
  return passes;
}

}  // namespace roadfleet
