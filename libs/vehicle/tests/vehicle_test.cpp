#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "roadfleet/vehicle/plausible_half_car.h"
#include "roadfleet/vehicle/reference_vehicles.h"
#include "roadfleet/vehicle/vehicle_yaml.h"

namespace roadfleet {
namespace {

HalfCarParameters table1() { return kTable1HalfCar; }

TEST(HalfCar, MatricesSymmetricPositiveDefinite) {
  const auto m = half_car_matrices(table1());
  EXPECT_TRUE(m.K.isApprox(m.K.transpose()));
  EXPECT_TRUE(m.C.isApprox(m.C.transpose()));
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(m.K);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
  // Static check: lifting the whole road by 1 m lifts every DOF by 1 m, no pitch.
  const Eigen::Vector4d x = m.K.ldlt().solve(m.B * Eigen::Vector2d(1, 1));
  EXPECT_NEAR(x(0), 1.0, 1e-12);
  EXPECT_NEAR(x(1), 0.0, 1e-12);
  EXPECT_NEAR(x(2), 1.0, 1e-12);
}

TEST(HalfCar, FrontBumpPitchesNoseUp) {
  const auto m = half_car_matrices(table1());
  const Eigen::Vector4d x = m.K.ldlt().solve(m.B * Eigen::Vector2d(0.01, 0));
  EXPECT_GT(x(1), 0.0);  // front rises: theta positive
}

TEST(HalfCar, ValidationNamesField) {
  auto p = table1();
  p.Kt2_N_per_m = -1;
  try {
    validate(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Kt2_N_per_m"), std::string::npos);
  }
  p = table1();
  p.Cs1_Ns_per_m = 0;  // undamped is allowed
  EXPECT_NO_THROW(validate(p));
  p.Is_kgm2 = NAN;
  EXPECT_THROW(validate(p), std::invalid_argument);
}

TEST(PlausibleHalfCar, ReferenceVehiclesInsideImplausibleOnesMeasured) {
  for (const HalfCarParameters& p : {kTable1HalfCar, kNominalCar, kNominalVan, kNominalBus})
    for (double e : plausibility_excess(p)) EXPECT_EQ(e, 0.0);
  // The scale does not matter: every mass, inertia, stiffness and damping x 7.
  HalfCarParameters big = kNominalCar;
  for (double* x : {&big.ms_kg, &big.Is_kgm2, &big.mu1_kg, &big.mu2_kg, &big.Ks1_N_per_m, &big.Ks2_N_per_m,
                    &big.Cs1_Ns_per_m, &big.Cs2_Ns_per_m, &big.Kt1_N_per_m, &big.Kt2_N_per_m})
    *x *= 7.0;
  for (double e : plausibility_excess(big)) EXPECT_EQ(e, 0.0);
  // A soft front tyre on a near-massless axle (what the consensus found on campaign seed
  // 167): static deflection and unsprung mass ratio out of range, by the log of the ratio.
  HalfCarParameters p = kTable1HalfCar;
  p.mu1_kg = 10.0;
  p.Kt1_N_per_m = 2.0e5;
  const auto e = plausibility_excess(p);
  const double m1 = p.ms_kg * p.D2_m / p.wheelbase_m();
  EXPECT_NEAR(e[3], std::log(9.81 * (m1 + p.mu1_kg) / p.Kt1_N_per_m / 0.12), 1e-12);
  EXPECT_NEAR(e[4], std::log(p.mu1_kg / m1 / 0.03), 1e-12);
  EXPECT_LT(e[4], 0.0);
  for (std::size_t i : {0u, 2u, 5u, 6u, 7u, 8u, 9u, 10u}) EXPECT_EQ(e[i], 0.0) << i;
  // A body without pitch inertia (a calibrated bus of campaign seed 225).
  HalfCarParameters flat = kNominalBus;
  flat.Is_kgm2 = 0.01 * flat.ms_kg * flat.D1_m * flat.D2_m;
  EXPECT_NEAR(plausibility_excess(flat)[10], std::log(0.01 / 0.2), 1e-12);
}

TEST(VehicleYaml, RoundTripAndErrors) {
  const auto dir = std::filesystem::temp_directory_path() / ("rf_vehicle_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::vector<Vehicle> fleet{{"veh-01", table1()}, {"veh-02", SprungMassParameters{15000, 3.5e6}}};
  save_vehicles(dir / "fleet.yaml", fleet);
  const auto back = load_vehicles(dir / "fleet.yaml");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].vehicle_id, "veh-01");
  EXPECT_EQ(std::get<HalfCarParameters>(back[0].parameters), table1());
  EXPECT_EQ(back[1].model(), VehicleModel::sprung_mass);

  std::ofstream(dir / "bad.yaml") << "vehicle_id: v\nmodel: half_car\nparameters: {ms_kg: 1}\n";
  try {
    load_vehicles(dir / "bad.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("bad.yaml"), std::string::npos);
    EXPECT_NE(msg.find("Is_kgm2"), std::string::npos);
  }
  std::ofstream(dir / "neg.yaml") << "vehicle_id: v\nmodel: sprung_mass\nparameters: {m_kg: -5, k_N_per_m: 1}\n";
  EXPECT_THROW(load_vehicles(dir / "neg.yaml"), std::runtime_error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace roadfleet
