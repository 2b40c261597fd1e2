// The paper reader on config/paper/keenahan2019.yaml, and its errors on bad files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "roadfleet/paper/keenahan2019.h"
#include "roadfleet/vehicle/reference_vehicles.h"

namespace roadfleet {
namespace {

const std::filesystem::path kPaperYaml = std::filesystem::path(ROADFLEET_SHARED_DIR) / "config/paper/keenahan2019.yaml";

TEST(Keenahan2019, ReadsThePaperFile) {
  const Keenahan2019 p = load_keenahan2019(kPaperYaml);
  EXPECT_DOUBLE_EQ(p.newmark.dt_s, 0.001);
  EXPECT_DOUBLE_EQ(p.newmark.gamma, 0.8);
  EXPECT_NEAR(p.newmark.beta, 0.25 * std::pow(0.5 + p.newmark.gamma, 2), 1e-12);
  EXPECT_DOUBLE_EQ(p.road.length_m, 100);
  EXPECT_EQ(p.road.iso8608_class, Iso8608Class::A);
  EXPECT_DOUBLE_EQ(p.road.tyre_patch_moving_average_m, 0.24);
  // The compiled-in reference vehicles are the paper's.
  EXPECT_EQ(p.figure3_sprung_mass, kFigure3SprungMass);
  EXPECT_EQ(p.table1_half_car, kTable1HalfCar);

  ASSERT_EQ(p.table2.vehicles.size(), 6u);
  ASSERT_EQ(p.table2.paper_found_m_over_k_s2.size(), 6u);
  EXPECT_EQ(p.table2.vehicles[4], (SprungMassParameters{13609, 1.108e6}));
  EXPECT_DOUBLE_EQ(p.table2.paper_found_m_over_k_s2[4], 0.0123);
  EXPECT_EQ(p.table2.initial_mean, (SprungMassParameters{10000, 3.0e5}));

  EXPECT_EQ(p.figure7.truth, (SprungMassParameters{14000, 3.5e6}));
  EXPECT_DOUBLE_EQ(p.figure7.m0_kg.step, 1000);
  EXPECT_DOUBLE_EQ(p.figure7.k0_N_per_m.last, 5.0e6);
  EXPECT_DOUBLE_EQ(p.figure7.point_a.m_over_k_s2(), p.figure7.truth.m_over_k_s2());

  ASSERT_EQ(p.table4.vehicles.size(), 6u);
  const HalfCarParameters v3{17265, 99601, 719, 1156, 408043, 993026, 10633, 21262, 1957895, 3666718, 2.375, 2.375};
  EXPECT_EQ(p.table4.vehicles[2], v3);
  EXPECT_DOUBLE_EQ(p.table4.initial_values.ms_kg, 8000);
  EXPECT_DOUBLE_EQ(p.table4.initial_values.D1_m, 2.0);

  EXPECT_DOUBLE_EQ(p.cross_entropy_elite_fraction, 0.10);
  EXPECT_DOUBLE_EQ(p.noise_snr_power_ratio, 100);
}

std::string error_of(const std::string& yaml_text) {
  const auto file = std::filesystem::temp_directory_path() / "roadfleet_paper_test.yaml";
  std::ofstream(file) << yaml_text;
  try {
    load_keenahan2019(file);
  } catch (const std::runtime_error& e) {
    std::filesystem::remove(file);
    return e.what();
  }
  std::filesystem::remove(file);
  return "";
}

TEST(Keenahan2019, BadFileNamesFieldAndLine) {
  std::ifstream in(kPaperYaml);
  const std::string good((std::istreambuf_iterator<char>(in)), {});
  std::string bad = good;
  bad.replace(bad.find("Ks1: 408043"), 11, "Ks1: stiff");
  const std::string e = error_of(bad);
  EXPECT_NE(e.find("half_car_fleet_table4.vehicles[2].Ks1: expected a number"), std::string::npos) << e;
  EXPECT_NE(e.find("roadfleet_paper_test.yaml:"), std::string::npos) << e;

  std::string missing = good;
  missing.replace(missing.find("elite_fraction"), 14, "elite_fractio");
  EXPECT_NE(error_of(missing).find("cross_entropy.elite_fraction: missing"), std::string::npos) << error_of(missing);

  std::string cls = good;
  cls.replace(cls.find("iso8608_class: A"), 16, "iso8608_class: Q");
  EXPECT_NE(error_of(cls).find("road.iso8608_class: expected an ISO 8608 class letter"), std::string::npos);
}

}  // namespace
}  // namespace roadfleet
