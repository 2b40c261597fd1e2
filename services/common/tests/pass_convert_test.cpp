#include <gtest/gtest.h>

#include <cmath>

#include "roadfleet/services/pass_convert.h"
#include "roadfleet/services/section_result_convert.h"

using namespace roadfleet;
using namespace roadfleet::services;

namespace {
Pass make_pass(std::size_t n, VehicleModel model = VehicleModel::half_car) {
  Pass p;
  p.vehicle_id = "veh-07";
  p.model = model;
  p.start_utc = "2026-12-01T10:00:00Z";
  for (std::size_t i = 0; i < n; ++i) {
    p.t_s.push_back(2.5 + 0.002 * static_cast<double>(i));
    p.accel_z_mps2.push_back(std::sin(0.01 * static_cast<double>(i)));
    if (model == VehicleModel::half_car) p.pitch_rate_radps.push_back(0.1 * std::cos(0.02 * static_cast<double>(i)));
    if (i % 100 == 7) p.fixes.push_back({i, 53.3 + 1e-6 * static_cast<double>(i), -6.22, 20.0});
  }
  return p;
}

void expect_same(const Pass& a, const Pass& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.vehicle_id, b.vehicle_id);
  EXPECT_EQ(a.model, b.model);
  EXPECT_EQ(a.start_utc, b.start_utc);
  EXPECT_EQ(a.wheelbase_m, b.wheelbase_m);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_NEAR(a.t_s[i], b.t_s[i], 1e-9) << i;
    ASSERT_EQ(a.accel_z_mps2[i], b.accel_z_mps2[i]);
  }
  EXPECT_EQ(a.pitch_rate_radps, b.pitch_rate_radps);
  ASSERT_EQ(a.fixes.size(), b.fixes.size());
  for (std::size_t k = 0; k < a.fixes.size(); ++k) {
    EXPECT_EQ(a.fixes[k].sample_index, b.fixes[k].sample_index);
    EXPECT_EQ(a.fixes[k].lat_deg, b.fixes[k].lat_deg);
  }
}
}  // namespace

TEST(PassConvert, UtcParsing) {
  EXPECT_EQ(utc_to_unix_ns("1970-01-01T00:00:01Z"), 1'000'000'000LL);
  EXPECT_EQ(utc_to_unix_ns("1970-01-01T00:00:01.25Z"), 1'250'000'000LL);
  EXPECT_THROW(utc_to_unix_ns("2026-12-01 10:00:00"), PassConvertError);
}

TEST(PassConvert, SingleChunkRoundTrip) {
  const Pass p = make_pass(1234);
  const auto chunks = to_dds_chunks(p, "agent-1", 5000);
  ASSERT_EQ(chunks.size(), 1u);
  EXPECT_EQ(chunks[0].chunk_count(), 1u);
  EXPECT_EQ(chunks[0].pass_id(), "veh-07@2026-12-01T10:00:00Z");
  EXPECT_EQ(chunks[0].start_unix_ns(), utc_to_unix_ns(p.start_utc) + 2'500'000'000LL);
  expect_same(p, from_dds(chunks[0]));
}

TEST(PassConvert, WheelbaseRoundTripAndUnknown) {
  Pass p = make_pass(2500);
  // Unknown: 0 on the wire, absent again after the round trip.
  auto c = to_dds_chunks(p, "agent-1", 5000);
  EXPECT_EQ(c[0].wheelbase_m(), 0.0);
  EXPECT_FALSE(from_dds(c[0]).wheelbase_m.has_value());
  c[0].wheelbase_m(std::nan(""));
  EXPECT_FALSE(from_dds(c[0]).wheelbase_m.has_value());
  // Known: every chunk carries it, the reassembled pass has it.
  p.wheelbase_m = 5.9;
  auto chunks = to_dds_chunks(p, "agent-1", 1000);
  ASSERT_EQ(chunks.size(), 3u);
  for (const auto& k : chunks) EXPECT_EQ(k.wheelbase_m(), 5.9);
  PassReassembler r;
  EXPECT_FALSE(r.add(chunks[0]));
  EXPECT_FALSE(r.add(chunks[1]));
  const auto done = r.add(chunks[2]);
  ASSERT_TRUE(done);
  const Pass back = from_dds(done->pass);
  ASSERT_TRUE(back.wheelbase_m.has_value());
  EXPECT_EQ(*back.wheelbase_m, 5.9);
  expect_same(p, back);
  // A chunk whose wheelbase contradicts the others drops the partial pass.
  PassReassembler r2;
  EXPECT_FALSE(r2.add(chunks[0]));
  fleet::Pass other = chunks[1];
  other.wheelbase_m(4.75);
  EXPECT_THROW(r2.add(other), PassConvertError);
  // Out of range (millimetres) or on a sprung mass: rejected with the reason.
  fleet::Pass bad = to_dds_chunks(p, "a", 5000)[0];
  bad.wheelbase_m(5900.0);
  try {
    from_dds(bad);
    ADD_FAILURE() << "no PassConvertError";
  } catch (const PassConvertError& e) {
    EXPECT_NE(std::string(e.what()).find("wheelbase_m"), std::string::npos) << e.what();
  }
  fleet::Pass sm = to_dds_chunks(make_pass(300, VehicleModel::sprung_mass), "a", 1000)[0];
  sm.wheelbase_m(4.6);
  EXPECT_THROW(from_dds(sm), PassConvertError);
}

TEST(PassConvert, SprungMassHasNoPitch) {
  const Pass p = make_pass(300, VehicleModel::sprung_mass);
  const auto c = to_dds_chunks(p, "a", 1000);
  EXPECT_TRUE(c[0].pitch_rate_radps().empty());
  expect_same(p, from_dds(c[0]));
}

TEST(PassConvert, ChunksReassembleOutOfOrder) {
  const Pass p = make_pass(2500);
  auto chunks = to_dds_chunks(p, "agent-1", 1000);
  ASSERT_EQ(chunks.size(), 3u);
  EXPECT_EQ(chunks[2].accel_z_mps2().size(), 500u);
  // Fix indices relative to the chunk.
  for (const auto& c : chunks)
    for (const auto& f : c.fixes()) EXPECT_LT(f.sample_index(), c.accel_z_mps2().size());
  PassReassembler r;
  EXPECT_FALSE(r.add(chunks[2]));
  EXPECT_FALSE(r.add(chunks[0]));
  EXPECT_FALSE(r.add(chunks[0]));  // duplicate ignored
  EXPECT_EQ(r.pending(), 1u);
  auto done = r.add(chunks[1]);
  ASSERT_TRUE(done);
  EXPECT_EQ(r.pending(), 0u);
  EXPECT_EQ(done->pass_id, chunks[0].pass_id());
  expect_same(p, from_dds(done->pass));
}

TEST(PassConvert, MissingChunkStaysPendingAndExpires) {
  const auto chunks = to_dds_chunks(make_pass(2500), "agent-1", 1000);
  PassReassembler r;
  EXPECT_FALSE(r.add(chunks[0]));
  EXPECT_FALSE(r.add(chunks[2]));
  EXPECT_EQ(r.pending(), 1u);
  EXPECT_TRUE(r.expire(std::chrono::steady_clock::now(), std::chrono::seconds(60)).empty());
  const auto gone = r.expire(std::chrono::steady_clock::now() + std::chrono::seconds(120), std::chrono::seconds(60));
  ASSERT_EQ(gone.size(), 1u);
  EXPECT_EQ(r.pending(), 0u);
}

TEST(PassConvert, BadChunksRejected) {
  auto chunks = to_dds_chunks(make_pass(2500), "agent-1", 1000);
  PassReassembler r;
  fleet::Pass huge = chunks[1];
  huge.chunk_count(4000000000u);
  EXPECT_THROW(r.add(huge), PassConvertError);
  fleet::Pass bad = chunks[1];
  bad.chunk_index(3);
  EXPECT_THROW(r.add(bad), PassConvertError);
  EXPECT_FALSE(r.add(chunks[0]));
  fleet::Pass other = chunks[1];
  other.sample_interval_s(0.001);
  EXPECT_THROW(r.add(other), PassConvertError);
  EXPECT_EQ(r.pending(), 0u);

  fleet::Pass single = to_dds_chunks(make_pass(300), "a", 1000)[0];
  single.model("unicycle");
  EXPECT_THROW(from_dds(single), PassConvertError);
  single.model("half_car");
  single.pitch_rate_radps().pop_back();
  EXPECT_THROW(from_dds(single), PassConvertError);
}

// Hostile senders: partial passes are bounded in number (in total and per vehicle) and in
// bytes; a refused chunk is not a verdict (PartialPassesFull), and what was held is freed.
TEST(PassConvert, PartialPassesAreBounded) {
  ReassemblyLimits lim;
  lim.max_partial_passes = 3;
  lim.max_partial_per_vehicle = 2;
  lim.max_partial_bytes = 1u << 20;
  PassReassembler r(lim);
  const auto chunks = to_dds_chunks(make_pass(3000), "agent", 1000);  // 3 chunks of 1000 samples
  const std::size_t chunk_bytes = chunk_payload_bytes(chunks[0]);
  EXPECT_EQ(chunk_bytes, 8u * 2000u + 32u * chunks[0].fixes().size());
  auto first = [&](const std::string& id, const std::string& vehicle) {
    fleet::Pass c = chunks[0];
    c.pass_id(id);
    c.vehicle_id(vehicle);
    return c;
  };
  EXPECT_FALSE(r.add(first("a", "v1")));
  EXPECT_FALSE(r.add(first("b", "v1")));
  EXPECT_THROW(r.add(first("c", "v1")), PartialPassesFull);  // v1 holds 2
  EXPECT_FALSE(r.add(first("d", "v2")));
  EXPECT_THROW(r.add(first("e", "v3")), PartialPassesFull);  // 3 held in total
  EXPECT_EQ(r.pending(), 3u);
  EXPECT_EQ(r.pending_bytes(), 3 * chunk_bytes);
  // A later chunk of a held pass still goes in; its completion frees its slot and bytes.
  fleet::Pass c1 = chunks[1], c2 = chunks[2];
  c1.pass_id("a");
  c2.pass_id("a");
  c1.vehicle_id("v1");
  c2.vehicle_id("v1");
  EXPECT_FALSE(r.add(c1));
  EXPECT_TRUE(r.add(c2));
  EXPECT_EQ(r.pending(), 2u);
  EXPECT_EQ(r.pending_bytes(), 2 * chunk_bytes);
  EXPECT_FALSE(r.add(first("c", "v1")));  // v1 has room again
  // Bytes: a chunk that would exceed max_partial_bytes drops its partial pass.
  ReassemblyLimits small = lim;
  small.max_partial_bytes = chunk_bytes + 10;
  PassReassembler rb(small);
  EXPECT_FALSE(rb.add(first("x", "v1")));
  fleet::Pass x1 = chunks[1];
  x1.pass_id("x");
  x1.vehicle_id("v1");
  EXPECT_THROW(rb.add(x1), PartialPassesFull);
  EXPECT_EQ(rb.pending(), 0u);
  EXPECT_EQ(rb.pending_bytes(), 0u);
  // Expiry frees too.
  EXPECT_EQ(r.expire(std::chrono::steady_clock::now() + std::chrono::hours(1), std::chrono::seconds(1)).size(), 3u);
  EXPECT_EQ(r.pending_bytes(), 0u);
  EXPECT_FALSE(r.add(first("f", "v1")));
}

TEST(SectionResultConvert, CalibrationRoundTrip) {
  VehicleCalibration c;
  c.vehicle_id = "veh-02";
  c.model = VehicleModel::half_car;
  c.parameters.vehicle_id = "veh-02";
  HalfCarParameters h{16200, 93457, 700, 1100, 4.0e5, 1.0e6, 1.0e4, 2.0e4, 1.75e6, 3.5e6, 2.375, 2.375};
  c.parameters.parameters = h;
  c.n_sections = 3;
  c.objective = 0.5;
  const auto d = to_dds(c, 4, 99);
  EXPECT_EQ(d.parameter_names().size(), 12u);
  EXPECT_EQ(d.parameter_names()[4], "Ks1_N_per_m");
  EXPECT_EQ(d.parameters()[4], 4.0e5);
  EXPECT_EQ(d.revision(), 4u);
  const auto back = from_dds(d);
  EXPECT_EQ(std::get<HalfCarParameters>(back.parameters.parameters), h);
  EXPECT_EQ(back.n_sections, 3u);
}

TEST(SectionResultConvert, ProfileFields) {
  SectionResult r;
  r.section.section_id = "R1/fwd/2";
  r.section.road_id = "R1";
  r.section.start_m = 200;
  r.section.end_m = 300;
  r.status = SectionStatus::solved;
  r.spacing_m = 0.05;
  r.chainage_m = {200, 200.05, 200.1};
  r.elevation_m = {1e-3, 2e-3, -1e-3};
  r.spread_m = {3e-4, 4e-4, 0.0};
  r.iri_m_per_km = 2.5;
  r.iso_class = Iso8608Class::B;
  r.n_passes = 5;
  r.n_vehicles = 3;
  r.vehicle_ids = {"a", "b", "c"};
  const auto s = to_dds(r, 7, 1);
  EXPECT_EQ(s.direction(), "fwd");
  EXPECT_EQ(s.iso8608_class(), "B");
  EXPECT_EQ(s.elevations_m().size(), 3u);
  EXPECT_NEAR(s.pass_spread_rms_m(), std::sqrt((9e-8 + 16e-8) / 3), 1e-12);
  EXPECT_EQ(s.revision(), 7u);
  EXPECT_EQ(s.vehicle_ids().size(), 3u);
}
