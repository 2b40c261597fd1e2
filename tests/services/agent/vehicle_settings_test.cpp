// The agent's vehicle settings on its passes, and through the spool (fleet-pass/1 text).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "roadfleet/vehicle_agent/pass_spool.h"
#include "roadfleet/vehicle_agent/vehicle_settings.h"

using namespace roadfleet;
using namespace roadfleet::services;

namespace {
Pass half_car_pass() {
  Pass p;
  p.vehicle_id = "veh-03";
  p.model = VehicleModel::half_car;
  p.start_utc = "2026-12-01T10:00:00Z";
  for (int i = 0; i < 200; ++i) {
    p.t_s.push_back(0.001 * i);
    p.accel_z_mps2.push_back(0.01 * i);
    p.pitch_rate_radps.push_back(0.0);
  }
  p.fixes.push_back({0, 53.3, -6.2, 20.0});
  return p;
}
}  // namespace

TEST(VehicleSettings, WheelbaseStampedAndKeptThroughTheSpool) {
  const VehicleSettings s{4.6};
  Pass p = half_car_pass();
  EXPECT_EQ(apply_vehicle_settings(s, p), "");
  ASSERT_TRUE(p.wheelbase_m);
  EXPECT_EQ(*p.wheelbase_m, 4.6);
  // A different value of the source is replaced, with a note naming the pass and both values.
  Pass q = half_car_pass();
  q.wheelbase_m = 5.2;
  const std::string note = apply_vehicle_settings(s, q);
  EXPECT_NE(note.find("veh-03@"), std::string::npos) << note;
  EXPECT_NE(note.find("5.200"), std::string::npos) << note;
  EXPECT_NE(note.find("4.600"), std::string::npos) << note;
  EXPECT_EQ(*q.wheelbase_m, 4.6);
  // Unknown: the pass keeps what it has.
  Pass r = half_car_pass();
  r.wheelbase_m = 5.2;
  apply_vehicle_settings(VehicleSettings{}, r);
  EXPECT_EQ(*r.wheelbase_m, 5.2);
  // Sprung mass: none.
  Pass m = half_car_pass();
  m.model = VehicleModel::sprung_mass;
  m.pitch_rate_radps.clear();
  apply_vehicle_settings(s, m);
  EXPECT_FALSE(m.wheelbase_m);

  const auto file = std::filesystem::temp_directory_path() / ("rf_settings_spool_" + std::to_string(::getpid()) + ".sqlite");
  std::filesystem::remove(file);
  {
    PassSpool spool(file);
    ASSERT_TRUE(spool.add(p));
    const auto back = spool.load(p.pass_id());
    ASSERT_TRUE(back);
    ASSERT_TRUE(back->wheelbase_m);
    EXPECT_EQ(*back->wheelbase_m, 4.6);
  }
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(file.string() + ext);
}

TEST(VehicleSettings, WheelbaseOutOfRangeNamesFileAndKey) {
  try {
    validate(VehicleSettings{4600.0}, "agent.yaml");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("agent.yaml: vehicle_agent.wheelbase_m"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(validate(VehicleSettings{5.9}, "agent.yaml"));
  EXPECT_NO_THROW(validate(VehicleSettings{}, "agent.yaml"));
}
