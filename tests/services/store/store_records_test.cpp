// fleet::SectionProfile / VehicleCalibration <-> store records, and sample validation.
#include <gtest/gtest.h>

#include <cmath>

#include "roadfleet/services/store_records.h"

using namespace roadfleet;

namespace {
fleet::SectionProfile sample() {
  fleet::SectionProfile s;
  s.section_id("R1/rev/4");
  s.road_id("R1");
  s.direction("rev");
  s.start_m(400.0);
  s.end_m(500.0);
  s.spacing_m(0.5);
  s.elevations_m({1e-3, -2e-3, 3e-3});
  s.pass_spread_m({1e-4, 2e-4, 3e-4});
  s.pass_spread_rms_m(2.2e-4);
  s.iri_m_per_km(3.25);
  s.iso8608_class("C");
  s.n_vehicles(4);
  s.n_passes(9);
  s.vehicle_ids({"a", "b", "c", "d"});
  s.revision(7);
  s.updated_unix_ns(1'800'000'000'123'456'789LL);
  s.iri_low_m_per_km(2.9);
  s.iri_high_m_per_km(3.7);
  s.flags("few_vehicles;wide_interval");
  return s;
}
}  // namespace

TEST(StoreRecords, SectionProfileRoundTripsEveryField) {
  const auto s = sample();
  const auto r = services::to_record(s);
  EXPECT_EQ(r.section_id, "R1/rev/4");
  EXPECT_EQ(r.direction, "rev");
  EXPECT_EQ(r.revision, 7u);
  EXPECT_EQ(r.vehicle_ids.size(), 4u);
  EXPECT_DOUBLE_EQ(r.pass_spread_rms_m, 2.2e-4);
  EXPECT_FALSE(r.bbox);
  EXPECT_DOUBLE_EQ(r.iri_low_m_per_km, 2.9);
  EXPECT_DOUBLE_EQ(r.iri_high_m_per_km, 3.7);
  EXPECT_EQ(r.flags, (std::vector<std::string>{"few_vehicles", "wide_interval"}));
  EXPECT_EQ(services::to_dds(r), s);  // fastddsgen types compare field by field
}

TEST(StoreRecords, IriIntervalUnknownOrHoldingTheIri) {
  auto s = sample();
  EXPECT_EQ(services::validate(s), "");
  // A writer that does not fill the interval (both 0) and NaN: unknown, accepted.
  s.iri_low_m_per_km(0.0);
  s.iri_high_m_per_km(0.0);
  EXPECT_EQ(services::validate(s), "");
  EXPECT_TRUE(std::isnan(services::to_record(s).iri_low_m_per_km));
  s.iri_low_m_per_km(std::nan(""));
  s.iri_high_m_per_km(std::nan(""));
  EXPECT_EQ(services::validate(s), "");
  // An interval that misses the IRI, or half known: rejected naming the fields.
  s.iri_low_m_per_km(3.3);
  s.iri_high_m_per_km(3.7);
  EXPECT_NE(services::validate(s).find("iri_low_m_per_km"), std::string::npos);
  s.iri_low_m_per_km(2.9);
  s.iri_high_m_per_km(std::nan(""));
  EXPECT_NE(services::validate(s).find("iri_high_m_per_km"), std::string::npos);
}

TEST(StoreRecords, CalibrationRoundTripsEveryField) {
  fleet::VehicleCalibration c;
  c.vehicle_id("veh-07");
  c.model("half_car");
  c.parameter_names({"ms_kg", "Ks1_N_per_m"});
  c.parameters({16200.0, 4.0e5});
  c.n_sections(12);
  c.objective(0.0125);
  c.revision(3);
  c.updated_unix_ns(99);
  const auto r = services::to_record(c);
  EXPECT_EQ(r.parameters, (std::vector<double>{16200.0, 4.0e5}));
  EXPECT_EQ(services::to_dds(r), c);
}

TEST(StoreRecords, ValidationNamesTheField) {
  EXPECT_EQ(services::validate(sample()), "");
  auto s = sample();
  s.section_id("");
  EXPECT_NE(services::validate(s).find("section_id"), std::string::npos);
  s = sample();
  s.direction("up");
  EXPECT_NE(services::validate(s).find("direction"), std::string::npos);
  s = sample();
  s.elevations_m({1.0, NAN, 2.0});
  EXPECT_NE(services::validate(s).find("elevations_m"), std::string::npos);
  s = sample();
  s.spacing_m(0.0);
  EXPECT_NE(services::validate(s).find("spacing_m"), std::string::npos);
  s = sample();
  s.pass_spread_m({1.0});
  EXPECT_NE(services::validate(s).find("pass_spread_m"), std::string::npos);
  s = sample();
  s.end_m(100.0);
  EXPECT_NE(services::validate(s).find("end_m"), std::string::npos);
  fleet::VehicleCalibration c;
  c.vehicle_id("v");
  c.parameter_names({"m_kg"});
  EXPECT_NE(services::validate(c).find("parameters"), std::string::npos);
  c.parameters({1.0});
  EXPECT_EQ(services::validate(c), "");
}
