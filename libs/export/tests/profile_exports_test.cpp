// Profile exports read back: ERD per section and per road (datums matched, gaps split), IRI
// at the report intervals recomputed from the profile with libs/roughness, GIS points with
// lat/lon from the road geometry.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "roadfleet/export/erd.h"
#include "roadfleet/export/export_files.h"
#include "roadfleet/export/iri_report.h"
#include "roadfleet/export/profile_points.h"
#include "roadfleet/export/profile_run.h"
#include "roadfleet/road/iso8608.h"
#include "roadfleet/roughness/iri.h"

namespace roadfleet {
namespace {

namespace fs = std::filesystem;

constexpr double kSpacing = 0.05;

/// A class C profile of the road's forward lane, 0..500 m (seeded).
RoadProfile lane_profile() {
  Iso8608Options o;
  o.max_frequency_cycles_per_m = 10.0;
  return generate_iso8608_profile(Iso8608Class::C, 500.0, kSpacing, 11, o);
}

/// Section k of the lane: [100k, 100(k+1)) with its own datum (+ offset_m), as an export.
SectionExport section_of(const RoadProfile& p, int k, double offset_m) {
  SectionExport s;
  s.road_id = "R1";
  s.direction = "fwd";
  s.section_id = "R1/fwd/" + std::to_string(k);
  s.start_m = 100.0 * k;
  s.end_m = 100.0 * (k + 1);
  const std::size_t first = static_cast<std::size_t>(std::lround(s.start_m / kSpacing));
  const std::size_t last = static_cast<std::size_t>(std::lround(s.end_m / kSpacing));  // exclusive
  for (std::size_t i = first; i < last && i < p.size(); ++i) {
    s.chainage_m.push_back(p.chainage_m(i));
    s.elevation_m.push_back(p.elevation_m[i] + offset_m);
  }
  s.iri_m_per_km = iri_m_per_km(s.chainage_m, s.elevation_m);
  s.updated_unix_ns = 1'797'000'000'000'000'000LL;  // 2026-12-11
  return s;
}

ErdFile read_erd_file(const fs::path& p) {
  std::ifstream in(p);
  EXPECT_TRUE(in.good()) << p;
  return read_erd(in, p.string());
}

/// Parses a CSV of numbers and text into rows of cells.
std::vector<std::vector<std::string>> csv_rows(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("roadfleet_profile_exports_" + std::to_string(::getpid()));
  TempDir() { fs::remove_all(path); }
  ~TempDir() { fs::remove_all(path); }
};

TEST(Erd, SectionFileReadsBackAsTheProfile) {
  const RoadProfile p = lane_profile();
  const SectionExport s = section_of(p, 2, 0.0123);
  const std::string text = erd_text(section_run(s), erd_section_title(section_run(s), s.section_id), s.updated_unix_ns);
  std::istringstream in(text);
  const ErdFile erd = read_erd(in, "R1_fwd_2.erd");
  EXPECT_EQ(erd.n_channels, 1u);
  ASSERT_EQ(erd.n_points, s.elevation_m.size());
  EXPECT_NEAR(erd.interval, kSpacing, 1e-12);
  EXPECT_NEAR(erd.start(), 200.0, 1e-9);
  ASSERT_EQ(erd.units.size(), 1u);
  EXPECT_EQ(erd.units[0], "mm");
  EXPECT_EQ(erd.keywords.at("XUNITS"), "m");
  EXPECT_NE(erd.keywords.at("TITLE").find("R1/fwd/2"), std::string::npos);
  EXPECT_EQ(erd.keywords.at("DATE"), "11/Dec/2026");
  double worst = 0;
  for (std::size_t k = 0; k < erd.n_points; ++k)
    worst = std::max(worst, std::abs(erd.values[0][k] * 1e-3 - s.elevation_m[k]));
  EXPECT_LT(worst, 0.51e-7);  // %.4f mm: half of 0.1 um
  // The IRI of the read-back profile is the section's.
  std::vector<double> x(erd.n_points), z(erd.n_points);
  for (std::size_t k = 0; k < erd.n_points; ++k) {
    x[k] = erd.start() + erd.interval * static_cast<double>(k);
    z[k] = erd.values[0][k] * 1e-3;
  }
  EXPECT_NEAR(iri_m_per_km(x, z), s.iri_m_per_km, 1e-4 * s.iri_m_per_km);
}

TEST(Erd, BadFilesNameTheLine) {
  const auto error_of = [](const std::string& text) {
    std::istringstream in(text);
    try {
      read_erd(in, "x.erd");
    } catch (const ErdError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of("hello\n"), "x.erd: line 1: expected ERDFILEV2.00 (an ERD file)");
  EXPECT_EQ(error_of("ERDFILEV2.00\n 1, 3, -1, 1, 5\n"),
            "x.erd: line 2: format line: expected 7 comma-separated fields, got 5");
  EXPECT_EQ(error_of("ERDFILEV2.00\n 1, 3, -1, 1, 5, 0.05, -1,\nTITLE   t\n1\n"), "x.erd: line 4: expected END (end of the header)");
  EXPECT_EQ(error_of("ERDFILEV2.00\n 1, 3, -1, 1, 5, 0.05, -1,\nEND\n1\n2\n"),
            "x.erd: line 5: expected 3 records (format line), got 2");
  EXPECT_EQ(error_of("ERDFILEV2.00\n 1, 3, -1, 1, 5, 0.05, -1,\nEND\n1\nx\n3\n"),
            "x.erd: line 5: record 2: expected 1 number(s)");
}

TEST(ProfileRun, RoadJoinsDatumsAndSplitsAtGaps) {
  const RoadProfile p = lane_profile();
  // Sections 0, 1, 2 and 4, each with its own datum; section 3 has no profile (a gap).
  std::vector<SectionExport> sections{section_of(p, 1, -0.02), section_of(p, 0, 0.01), section_of(p, 2, 0.035),
                                      section_of(p, 4, -0.004)};
  SectionExport missing = section_of(p, 3, 0.0);
  missing.chainage_m.clear();
  missing.elevation_m.clear();
  sections.push_back(missing);
  const auto runs = road_profile_runs(sections);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].section_ids, (std::vector<std::string>{"R1/fwd/0", "R1/fwd/1", "R1/fwd/2"}));
  EXPECT_NEAR(runs[0].start_m, 0.0, 1e-12);
  EXPECT_EQ(runs[0].size(), 6000u);
  EXPECT_EQ(runs[0].section_at(1999), "R1/fwd/0");
  EXPECT_EQ(runs[0].section_at(2000), "R1/fwd/1");
  EXPECT_EQ(runs[1].section_ids, (std::vector<std::string>{"R1/fwd/4"}));
  EXPECT_NEAR(runs[1].start_m, 400.0, 1e-9);

  // Datums matched: the joined run is the true lane less one constant, to within what the
  // slope extrapolation over one step leaves at each of the two joins.
  const double c = runs[0].elevation_m[0] - p.elevation_m[0];
  double worst = 0, step2 = 0;
  for (std::size_t k = 0; k < runs[0].size(); ++k) worst = std::max(worst, std::abs(runs[0].elevation_m[k] - c - p.elevation_m[k]));
  for (std::size_t k = 1; k + 1 < 6000; ++k)
    step2 = std::max(step2, std::abs(p.elevation_m[k + 1] - 2 * p.elevation_m[k] + p.elevation_m[k - 1]));
  EXPECT_LE(worst, 2 * step2 + 1e-12);
  // Its IRI is the lane's; the sections laid end to end without the datum match are not.
  std::vector<double> x(6000), z(p.elevation_m.begin(), p.elevation_m.begin() + 6000), stepped;
  for (std::size_t k = 0; k < 6000; ++k) x[k] = p.chainage_m(k);
  for (std::size_t i : {1, 0, 2})  // sections 0, 1, 2 as given, each on its own datum
    stepped.insert(stepped.end(), sections[i].elevation_m.begin(), sections[i].elevation_m.end());
  const double iri_true = iri_m_per_km(x, z), iri_joined = iri_m_per_km(runs[0].chainage_m(), runs[0].elevation_m);
  EXPECT_NEAR(iri_joined, iri_true, 0.002 * iri_true);
  EXPECT_GT(std::abs(iri_m_per_km(x, stepped) - iri_true), 0.05 * iri_true);
}

TEST(IriReport, IntervalsRecomputedFromTheProfile) {
  const RoadProfile p = lane_profile();
  // One 500 m section (no joins): the run is the profile itself, 0 .. 499.95 m.
  SectionExport whole;
  whole.section_id = "R1/fwd/0";
  whole.road_id = "R1";
  whole.direction = "fwd";
  for (std::size_t i = 0; i < 10000; ++i) {
    whole.chainage_m.push_back(p.chainage_m(i));
    whole.elevation_m.push_back(p.elevation_m[i]);
  }
  const auto runs = road_profile_runs(std::vector<SectionExport>{whole});
  ASSERT_EQ(runs.size(), 1u);
  // The lane's true profile has its sample at 500 m; the run (sections cover [start, end))
  // ends at 499.95 m and its last interval is completed by extending the last step.
  std::vector<double> x(10001), z(p.elevation_m.begin(), p.elevation_m.begin() + 10001);
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = p.chainage_m(k);
  for (const auto& interval : kIriReportIntervals) {
    const auto rows = iri_intervals(runs[0], interval.length_m);
    const auto expected = iri_segments(x, z, interval.length_m, 0.0);
    ASSERT_EQ(rows.size(), expected.size()) << interval.name;
    ASSERT_EQ(rows.size(), static_cast<std::size_t>(std::floor(500.0 / interval.length_m + 1e-9))) << interval.name;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      EXPECT_NEAR(rows[i].start_m, interval.length_m * static_cast<double>(i), 1e-9);
      const bool extended = i + 1 == rows.size() && rows[i].end_m > 499.95;
      EXPECT_NEAR(rows[i].iri_m_per_km, expected[i].iri_m_per_km, (extended ? 0.02 : 1e-9) * expected[i].iri_m_per_km)
          << interval.name << " " << i;
      EXPECT_NEAR(rows[i].iri_in_per_mi(), rows[i].iri_m_per_km * 63.36, 1e-9);
    }
  }
  // Five 100 m sections joined: each 100 m interval is the section's own IRI but for the
  // Golden Car carried over from the previous interval and the datum match at the joins.
  std::vector<SectionExport> sections;
  for (int k = 0; k < 5; ++k) sections.push_back(section_of(p, k, 0.0));
  const auto joined = road_profile_runs(sections);
  ASSERT_EQ(joined.size(), 1u);
  const auto rows = iri_intervals(joined[0], 100.0);
  ASSERT_EQ(rows.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(rows[k].section_id, sections[k].section_id);
    EXPECT_NEAR(rows[k].iri_m_per_km, sections[k].iri_m_per_km, (k == 0 ? 0.005 : 0.05) * sections[k].iri_m_per_km);
  }
  // A run that starts off the grid starts its intervals at the next multiple.
  ProfileRun late = runs[0];
  late.start_m = 3.0;
  const auto shifted = iri_intervals(late, 10.0);
  ASSERT_FALSE(shifted.empty());
  EXPECT_NEAR(shifted[0].start_m, 10.0, 1e-9);
}

TEST(WriteExport, ProfileExportFilesReadBack) {
  TempDir dir;
  const RoadProfile p = lane_profile();
  auto net = generate_road_network({smooth_curved_road_spec("R1", {53.30, -6.22}, 45.0, 500.0, 60.0)});
  std::vector<SectionExport> sections;
  for (int k : {0, 1, 3, 4}) sections.push_back(section_of(p, k, 0.001 * k));
  const ExportSummary w = write_export(dir.path, sections, {}, &net.network);
  EXPECT_EQ(w.erd_sections, 4u);
  EXPECT_EQ(w.erd_roads, 2u);
  EXPECT_EQ(w.point_files, 1u);
  // Sections.
  for (const auto& s : sections) {
    const ErdFile erd = read_erd_file(dir.path / "erd" / "sections" / (section_file_stem(s.section_id) + ".erd"));
    ASSERT_EQ(erd.n_points, s.elevation_m.size());
    EXPECT_NEAR(erd.start(), s.start_m, 1e-9);
    EXPECT_NEAR(erd.values[0][1000] * 1e-3, s.elevation_m[1000], 0.51e-7);
  }
  // Roads: a gap at section 2, so two parts.
  const ErdFile part1 = read_erd_file(dir.path / "erd" / "roads" / "R1_fwd_part1.erd");
  const ErdFile part2 = read_erd_file(dir.path / "erd" / "roads" / "R1_fwd_part2.erd");
  EXPECT_FALSE(fs::exists(dir.path / "erd" / "roads" / "R1_fwd.erd"));
  EXPECT_EQ(part1.n_points, 4000u);
  EXPECT_NEAR(part1.start(), 0.0, 1e-9);
  EXPECT_EQ(part2.n_points, 4000u);
  EXPECT_NEAR(part2.start(), 300.0, 1e-9);
  // IRI files: recomputed from the road ERD files read back.
  std::vector<double> x2(part2.n_points), z2(part2.n_points);
  for (std::size_t k = 0; k < part2.n_points; ++k) {
    x2[k] = part2.start() + part2.interval * static_cast<double>(k);
    z2[k] = part2.values[0][k] * 1e-3;
  }
  // The last step extended to 500 m (iri_report.h).
  x2.push_back(500.0);
  z2.push_back(2 * z2.back() - z2[z2.size() - 2]);
  const auto rows = csv_rows(dir.path / "iri" / "iri_10m.csv");
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows[0], (std::vector<std::string>{"road_id", "direction", "interval_m", "start_m", "end_m", "iri_m_per_km",
                                               "iri_in_per_mi", "section_id"}));
  const auto expected = iri_segments(x2, z2, 10.0, 300.0);
  std::size_t checked = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 8u);
    const double start = std::stod(rows[i][3]);
    if (start < 300.0) continue;
    const auto& e = expected.at(checked++);
    EXPECT_NEAR(start, e.start_m, 1e-9);
    EXPECT_NEAR(std::stod(rows[i][5]), e.iri_m_per_km, 2e-4 * e.iri_m_per_km);
    EXPECT_NEAR(std::stod(rows[i][6]), e.iri_m_per_km * 63.36, 2e-4 * e.iri_m_per_km * 63.36);
  }
  EXPECT_EQ(checked, 20u);  // 300 .. 500 m
  EXPECT_EQ(csv_rows(dir.path / "iri" / "iri_100m.csv").size(), 1u + 2 + 2);  // 0-200, 300-500
  // 0.1 mi = 160.9344 m: 0-160.9 and 321.9-482.8 (aligned on road chainage).
  const auto mile_rows = csv_rows(dir.path / "iri" / "iri_0.1mi.csv");
  ASSERT_EQ(mile_rows.size(), 1u + 1 + 1);
  EXPECT_NEAR(std::stod(mile_rows[2][3]), 2 * 160.9344, 1e-6);
  EXPECT_NEAR(std::stod(mile_rows[2][4]), 3 * 160.9344, 1e-6);
  EXPECT_EQ(mile_rows[2][7], "R1/fwd/3");
  // Points: every sample, positions on the road.
  const auto points = csv_rows(dir.path / "points" / "R1_fwd.csv");
  ASSERT_EQ(points.size(), 1u + 8000u);
  EXPECT_EQ(points[0], (std::vector<std::string>{"section_id", "chainage_m", "lat_deg", "lon_deg", "elevation_m"}));
  const Road& road = net.network.roads().front();
  for (std::size_t i : {std::size_t{1}, std::size_t{2500}, std::size_t{8000}}) {
    const double x = std::stod(points[i][1]);
    const GeoPoint g = point_at_chainage(road, x);
    EXPECT_NEAR(std::stod(points[i][2]), g.lat_deg, 1e-8);
    EXPECT_NEAR(std::stod(points[i][3]), g.lon_deg, 1e-8);
  }
  EXPECT_EQ(points[1][0], "R1/fwd/0");
  EXPECT_NEAR(std::stod(points[1][2]), road.vertices.front().lat_deg, 1e-8);
  EXPECT_EQ(points[8000][0], "R1/fwd/4");
  EXPECT_NEAR(std::stod(points[8000][1]), 499.95, 1e-9);
}

}  // namespace
}  // namespace roadfleet
