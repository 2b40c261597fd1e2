// A later campaign on a deteriorated road: same road and fleet, rougher on the chosen
// sections only, other drives and dates.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "roadfleet/roughness/iri.h"
#include "roadfleet/scenario/scenario.h"

namespace roadfleet {
namespace {

ScenarioConfig base_config() {
  ScenarioConfig c;
  c.road_length_m = 500;
  c.max_start_offset_m = 50;
  c.vehicles = 2;
  c.passes_per_vehicle = 1;
  c.reverse_passes_per_vehicle = 1;
  c.sample_rate_hz = 500;
  return c;
}

double section_iri(const RoadProfile& p, std::size_t k) {
  return iri_segments(p, 100.0, 100.0 * static_cast<double>(k)).front().iri_m_per_km;
}

TEST(Deterioration, RougherOnTheChosenSectionsOnly) {
  const ScenarioConfig before = base_config();
  ScenarioConfig after = before;
  after.start_utc_date = "2027-06-01";
  after.drive_seed = 77;
  after.deteriorated_sections = {1, 3};
  after.deterioration_factor = 1.8;
  const Scenario a = simulate_scenario(before), b = simulate_scenario(after);
  for (const auto direction : {TravelDirection::forward, TravelDirection::reverse}) {
    const RoadProfile& pa = true_profile(a, direction);
    const RoadProfile& pb = true_profile(b, direction);
    ASSERT_EQ(pa.size(), pb.size());
    for (std::size_t k = 0; k < 4; ++k) {
      const double ia = section_iri(pa, k), ib = section_iri(pb, k);
      if (k == 1 || k == 3)
        EXPECT_NEAR(ib / ia, 1.8, 0.15) << "section " << k;  // IRI is linear in elevation; ramps at the ends
      else
        EXPECT_NEAR(ib / ia, 1.0, 0.02) << "section " << k;  // the Golden Car's memory of the neighbour
    }
    // Away from the deteriorated stretches (and the tyre patch's reach) the road is the same.
    for (std::size_t i = 0; i < pa.size(); ++i) {
      const double x = pa.chainage_m(i);
      if ((x > 1 && x < 99) || (x > 201 && x < 299) || x > 401) ASSERT_EQ(pa.elevation_m[i], pb.elevation_m[i]) << x;
    }
  }
  // Same fleet, other drives, later dates.
  ASSERT_EQ(a.vehicles.size(), b.vehicles.size());
  for (std::size_t v = 0; v < a.vehicles.size(); ++v) {
    EXPECT_EQ(a.vehicles[v].vehicle_id, b.vehicles[v].vehicle_id);
    EXPECT_EQ(std::get<HalfCarParameters>(a.vehicles[v].parameters).Ks1_N_per_m,
              std::get<HalfCarParameters>(b.vehicles[v].parameters).Ks1_N_per_m);
  }
  ASSERT_EQ(a.passes.size(), b.passes.size());
  EXPECT_NE(a.passes[0].t_s.size(), b.passes[0].t_s.size());  // another recording start
  EXPECT_TRUE(b.passes[0].start_utc.starts_with("2027-06-01T"));
}

TEST(Deterioration, PotholesDeepenTheSection) {
  ScenarioConfig c = base_config();
  c.deteriorated_sections = {2};
  c.potholes_per_section = 3;
  c.pothole_depth_m = 0.02;
  RoadProfile flat;
  flat.start_m = 0;
  flat.spacing_m = 0.02;
  flat.elevation_m.assign(25001, 0.0);
  const RoadProfile p = deteriorate_profile(flat, c);
  double deepest = 0;
  std::size_t dipped = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double x = p.chainage_m(i);
    if (p.elevation_m[i] < 0) {
      ++dipped;
      EXPECT_TRUE(x > 205 && x < 295) << x;
    }
    deepest = std::min(deepest, p.elevation_m[i]);
  }
  EXPECT_LE(deepest, -0.01);   // at least half the depth
  EXPECT_GE(deepest, -0.02);
  EXPECT_GT(dipped, 3u * 25);  // three dips of >= 0.6 m at 0.02 m (they may overlap)
  EXPECT_EQ(deteriorate_profile(flat, c).elevation_m, p.elevation_m);  // seeded
}

TEST(Deterioration, ConfigKeys) {
  const auto path = std::filesystem::temp_directory_path() / ("rf_det_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << "scenario:\n  road_length_m: 1000\n  deteriorated_sections: [3, 4]\n  deterioration_factor: 1.5\n"
                         "  potholes_per_section: 2\n  drive_seed: 9\n";
  const auto c = load_scenario_config(path);
  EXPECT_EQ(c.deteriorated_sections, (std::vector<std::size_t>{3, 4}));
  EXPECT_EQ(c.deterioration_factor, 1.5);
  EXPECT_EQ(c.potholes_per_section, 2u);
  EXPECT_EQ(c.drive_seed, 9u);
  const auto error_of = [&](const std::string& text) {
    std::ofstream(path) << text;
    try {
      load_scenario_config(path);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("scenario:\n  road_length_m: 1000\n  deteriorated_sections: [10]\n")
                .find("deteriorated_sections: 10 is not a section of the road (0..9)"),
            std::string::npos);
  EXPECT_NE(error_of("scenario:\n  deteriorated_sections: three\n").find("deteriorated_sections: expected a list"),
            std::string::npos);
  EXPECT_NE(error_of("scenario:\n  deterioration_factor: 0\n").find("deterioration_factor: must be > 0"),
            std::string::npos);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace roadfleet
