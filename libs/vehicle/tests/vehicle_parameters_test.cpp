#include <gtest/gtest.h>

#include "roadfleet/vehicle/reference_vehicles.h"
#include "roadfleet/vehicle/vehicle_parameters.h"

namespace roadfleet {
namespace {

TEST(VehicleParameters, NamesAndValuesInModelOrder) {
  const HalfCarParameters hc = kTable1HalfCar;
  const NamedParameters h = named_parameters({"veh-01", hc});
  ASSERT_EQ(h.names.size(), kHalfCarParameterCount);
  ASSERT_EQ(h.values.size(), kHalfCarParameterCount);
  EXPECT_EQ(h.names.front(), "ms_kg");
  EXPECT_EQ(h.names.back(), "D2_m");
  EXPECT_EQ(h.values.front(), hc.ms_kg);
  EXPECT_EQ(h.values[4], hc.Ks1_N_per_m);
  EXPECT_EQ(h.values.back(), hc.D2_m);
  const NamedParameters s = named_parameters({"veh-02", kFigure3SprungMass});
  EXPECT_EQ(s.names, (std::vector<std::string>{"m_kg", "k_N_per_m"}));
  EXPECT_EQ(s.values, (std::vector<double>{15000, 3.5e6}));
  EXPECT_EQ(vehicle_parameter_names(VehicleModel::sprung_mass), s.names);
}

}  // namespace
}  // namespace roadfleet
