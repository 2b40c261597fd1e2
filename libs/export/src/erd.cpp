#include "roadfleet/export/erd.h"

#include <cmath>
#include <cstdio>
#include <istream>
#include <ostream>
#include <sstream>

#include "roadfleet/store/unix_time.h"

namespace roadfleet {
namespace {

/// Keyword padded to the 8 characters of an ERD keyword field.
std::string keyword(std::string_view k) {
  std::string s(k);
  s.resize(8, ' ');
  return s;
}

std::string one_line(std::string_view s) {
  std::string o(s);
  for (char& c : o)
    if (c == '\n' || c == '\r') c = ' ';
  return o;
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

/// dd/Mon/yyyy (UTC), as LTPP's ERD files write DATE.
std::string erd_date(std::int64_t unix_ns) { return format_utc(unix_ns, "%d/%b/%Y"); }

std::string trim(std::string s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

}  // namespace

void write_erd(const ProfileRun& run, std::ostream& out, std::string_view title,
               std::optional<std::int64_t> updated_unix_ns) {
  if (run.size() < 2) throw std::invalid_argument("write_erd: a profile run needs at least 2 samples");
  if (!(run.spacing_m > 0) || !std::isfinite(run.spacing_m))
    throw std::invalid_argument("write_erd: spacing_m must be positive");
  char line[160];
  out << "ERDFILEV2.00\n";
  std::snprintf(line, sizeof line, "%6d,%7zu,%7d,%7d,%7d,%13.4f,%7d,\n", 1, run.size(), -1, 1, 5, run.spacing_m, -1);
  out << line;
  out << keyword("TITLE") << one_line(title) << "\n"
      << keyword("SHORTNAM") << keyword("Elev") << "\n"
      << keyword("LONGNAME") << keyword("Elevation") << "\n"
      << keyword("UNITSNAM") << keyword("mm") << "\n"
      << keyword("XUNITS") << "m\n"
      << keyword("GENNAME") << "Distance\n"
      << keyword("XSTART") << fmt("%.4f", run.start_m) << "\n";
  if (updated_unix_ns) out << keyword("DATE") << erd_date(*updated_unix_ns) << "\n";
  out << "END\n";
  for (double z : run.elevation_m) {
    std::snprintf(line, sizeof line, "%.4f\n", z * 1e3);
    out << line;
  }
}

std::string erd_text(const ProfileRun& run, std::string_view title, std::optional<std::int64_t> updated_unix_ns) {
  std::ostringstream o;
  write_erd(run, o, title, updated_unix_ns);
  return o.str();
}

std::string erd_section_title(const ProfileRun& run, std::string_view section_id) {
  return "roadfleet " + std::string(section_id) + ": road " + run.road_id + " " + run.direction + ", chainage " +
         fmt("%.3f", run.start_m) + " to " + fmt("%.3f", run.end_m()) + " m";
}

std::string erd_road_title(const ProfileRun& run) {
  std::string t = "roadfleet road " + run.road_id + " " + run.direction + ": chainage " + fmt("%.3f", run.start_m) +
                  " to " + fmt("%.3f", run.end_m()) + " m";
  if (!run.section_ids.empty())
    t += ", sections " + run.section_ids.front() + " to " + run.section_ids.back() + " (" +
         std::to_string(run.section_ids.size()) + ")";
  return t;
}

double ErdFile::start() const {
  const auto it = keywords.find("XSTART");
  if (it == keywords.end()) return 0.0;
  try {
    return std::stod(it->second);
  } catch (const std::exception&) {
    return 0.0;
  }
}

ErdFile read_erd(std::istream& in, const std::string& source) {
  std::size_t line_no = 0;
  std::string line;
  const auto fail = [&](const std::string& what) {
    throw ErdError(source + ": line " + std::to_string(line_no) + ": " + what);
  };
  const auto next = [&]() {
    if (!std::getline(in, line)) return false;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  };
  if (!next() || trim(line) != "ERDFILEV2.00") fail("expected ERDFILEV2.00 (an ERD file)");
  if (!next()) fail("expected the format line (7 comma-separated fields)");
  std::vector<std::string> fields;
  {
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');)
      if (!trim(f).empty()) fields.push_back(trim(f));
  }
  if (fields.size() != 7) fail("format line: expected 7 comma-separated fields, got " + std::to_string(fields.size()));
  ErdFile erd;
  try {
    const long nchan = std::stol(fields[0]), npts = std::stol(fields[1]);
    erd.interval = std::stod(fields[5]);
    if (nchan <= 0 || npts <= 0) fail("format line: channels and points must be positive");
    erd.n_channels = static_cast<std::size_t>(nchan);
    erd.n_points = static_cast<std::size_t>(npts);
  } catch (const ErdError&) {
    throw;
  } catch (const std::exception&) {
    fail("format line: expected numbers, got '" + line + "'");
  }
  if (!(erd.interval > 0) || !std::isfinite(erd.interval)) fail("format line: the sample interval must be positive");
  bool ended = false;
  while (next()) {
    if (trim(line) == "END" || trim(line) == "END OF HEADER") {
      ended = true;
      break;
    }
    const std::string k = trim(line.substr(0, std::min<std::size_t>(8, line.size())));
    const std::string value = line.size() > 8 ? line.substr(8) : "";
    erd.keywords[k] = value;
    if (k == "UNITSNAM") {
      erd.units.clear();
      for (std::size_t c = 0; c < erd.n_channels; ++c)
        erd.units.push_back(c * 8 < value.size() ? trim(value.substr(c * 8, 8)) : "");
    }
  }
  if (!ended) fail("expected END (end of the header)");
  erd.values.assign(erd.n_channels, {});
  std::size_t records = 0;
  while (next()) {
    if (trim(line).empty()) continue;
    std::istringstream ss(line);
    for (std::size_t c = 0; c < erd.n_channels; ++c) {
      double v = 0;
      if (!(ss >> v) || !std::isfinite(v))
        fail("record " + std::to_string(records + 1) + ": expected " + std::to_string(erd.n_channels) + " number(s)");
      erd.values[c].push_back(v);
    }
    ++records;
  }
  if (records != erd.n_points)
    fail("expected " + std::to_string(erd.n_points) + " records (format line), got " + std::to_string(records));
  return erd;
}

}  // namespace roadfleet
