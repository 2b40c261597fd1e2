// Through junctions (docs/decisions.md D19): a network where R2 continues from R1's end and
// R3 branches off there, driven by nobody; passes from the exact state-space model
// (libs/campaign) drive R1 then R2 (or back), recording from before the route's start to
// after its end, so every pass covers every section of the route.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <set>

#include "roadfleet/campaign/campaign.h"
#include "roadfleet/pipeline/evaluation.h"
#include "roadfleet/pipeline/section_solver.h"

namespace roadfleet {
namespace {

CampaignSpec junction_campaign() {
  CampaignSpec c;
  c.campaign_id = "J1";
  c.seed = 17;
  c.network = true;
  c.road_length_m = 200.0;
  c.second_road_length_m = 200.0;
  c.branch_road_length_m = 150.0;
  c.turn_deg = 30.0;
  c.family = FleetFamily::paper_table4;
  c.vehicles = 5;
  c.passes_min = c.passes_max = 2;
  c.reverse_probability = 0.5;
  c.speed_mode = SpeedMode::constant;
  c.speed_min_mps = 14.0;
  c.speed_max_mps = 20.0;
  c.start_spread_m = 30.0;
  c.start_fraction_max = 0.0;  // recording starts before the route and ends after it
  c.end_spread_m = 30.0;
  c.end_fraction_min = 1.0;
  c.sample_rate_hz = 500.0;
  c.snr_power_ratio = 300.0;
  c.gnss.kind = GnssErrorKind::white;
  c.gnss.sigma_m = 1.0;
  c.gnss.rate_hz = 5.0;
  return c;
}

// The sections next to the junction, both directions: R1's last and R2's first.
std::vector<std::string> junction_sections(const RoadNetwork& net) {
  std::vector<std::string> out;
  for (TravelDirection d : {TravelDirection::forward, TravelDirection::reverse}) {
    out.push_back(net.sections(*net.find("R1"), d).back().section_id);
    out.push_back(net.sections(*net.find("R2"), d).front().section_id);
  }
  return out;
}

// The pipeline settings of these tests: each vehicle's true wheelbase given, so that
// segmenting does not estimate it (wheelbase_estimate.h; not what is tested here).
PipelineConfig junction_config(const Campaign& c) {
  PipelineConfig config;
  for (const PassTruth& t : c.pass_truths) config.wheelbase_m[t.vehicle_id] = t.wheelbase_m;
  return config;
}

// Passes with a segment on each section.
std::map<std::string, std::size_t> segments_per_section(const Campaign& c, const PipelineConfig& config) {
  std::map<std::string, std::size_t> out;
  const NetworkProjector projector(c.network.network);
  for (const Pass& p : c.passes)
    for (const PassSegment& s : segment_pass(projector, p, config)) ++out[s.section_id];
  return out;
}

TEST(Junction, PassesKeepTheirSpanAcrossTheJunction) {
  const Campaign c = generate_campaign(junction_campaign());
  const RoadNetwork& net = c.network.network;
  std::map<TravelDirection, std::size_t> passes_in;
  for (const auto& t : c.pass_truths) ++passes_in[t.direction];
  PipelineConfig off = junction_config(c);
  off.junction.continuation_m = 0.0;  // as before: spans end at the junction
  const auto before = segments_per_section(c, off);
  const auto after = segments_per_section(c, junction_config(c));
  const auto count = [](const std::map<std::string, std::size_t>& m, const std::string& id) {
    const auto it = m.find(id);
    return it == m.end() ? std::size_t{0} : it->second;
  };
  for (const std::string& id : junction_sections(net)) {
    const TravelDirection d = id.find("/fwd/") != std::string::npos ? TravelDirection::forward : TravelDirection::reverse;
    std::printf("%-8s passes over it %zu: segments before %zu, with the junction %zu\n", id.c_str(), passes_in[d],
                count(before, id), count(after, id));
    EXPECT_EQ(count(after, id), passes_in[d]) << id;  // every pass in that direction
  }
  // Before, the section entered after the junction was covered by no pass.
  EXPECT_EQ(count(before, "R2/fwd/0"), 0u);
  EXPECT_EQ(count(before, "R1/rev/1"), 0u);
  // Nobody drives R3: no segment there.
  for (const auto& [id, n] : after) EXPECT_NE(id.rfind("R3/", 0), 0u) << id << ": " << n << " segments";
}

TEST(Junction, Slow_SectionsOnBothSidesGetProfilesUndrivenRoadNone) {
  const Campaign c = generate_campaign(junction_campaign());
  const RoadNetwork& net = c.network.network;
  const PipelineConfig config = junction_config(c);
  CalibrationBook book = make_calibration_book(config);
  const SolveReport rep = solve_offline(net, c.passes, config, book);
  std::map<std::string, const SectionResult*> by_id;
  for (const auto& r : rep.sections) by_id[r.section.section_id] = &r;
  std::set<std::string> expected;
  for (const auto& e : expected_sections(c, config.min_distinct_vehicles)) expected.insert(e.section_id);

  std::size_t covered = 0, expected_at_junction = 0;
  for (const std::string& id : junction_sections(net)) {
    if (!expected.count(id)) continue;  // fewer than 3 vehicles drove that direction
    ++expected_at_junction;
    const auto it = by_id.find(id);
    ASSERT_NE(it, by_id.end()) << id << " not attempted";
    const SectionResult& r = *it->second;
    ASSERT_TRUE(r.has_profile()) << id << ": " << r.status << " " << r.message;
    ++covered;
    // Reported on the whole section: the junction is no road end for a through pass.
    EXPECT_NEAR(r.reported_start_m(), r.section.start_m, 0.06) << id;
    EXPECT_NEAR(r.reported_end_m(), r.section.end_m, 0.06) << id;
    const LaneTruth* truth = c.truth(r.section.road_id, r.section.direction);
    const auto e = evaluate_profile(id, r.chainage_m, r.elevation_m, truth->profile,
                                    r.section.direction == TravelDirection::reverse);
    std::printf("%-8s %zu passes %zu vehicles: IRI %.3f (90 %% %.3f .. %.3f), true %.3f (%+.1f %%), rho %.3f\n",
                id.c_str(), r.n_passes, r.n_vehicles, r.iri_m_per_km, r.iri_interval.low_m_per_km,
                r.iri_interval.high_m_per_km, e.iri_true_m_per_km, 100 * (r.iri_m_per_km / e.iri_true_m_per_km - 1),
                e.iri_filtered_correlation);
    EXPECT_LT(std::abs(r.iri_m_per_km / e.iri_true_m_per_km - 1), 0.15) << id;
  }
  std::printf("sections next to the junction with a profile: %zu of %zu expected (%.1f s)\n", covered,
              expected_at_junction, rep.seconds);
  EXPECT_GE(expected_at_junction, 2u);  // the campaign drives at least one direction with >= 3 vehicles
  for (const auto& r : rep.sections)
    EXPECT_FALSE(r.section.road_id == "R3" && r.has_profile()) << r.section.section_id << " got a profile";
}

}  // namespace
}  // namespace roadfleet
