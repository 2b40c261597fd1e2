// A section's passes registered to each other (section_alignment.h) before the search, on
// a campaign of the exact state-space model (libs/campaign): mixed cars, vans, buses and
// trucks, unknown to the solver and inverted with the nominal Table 1 truck, at 20-25 m/s
// with 1 Hz GNSS whose Gauss-Markov error (2.4 m, 11 s) leaves each pass metres off:
// held-out S407's conditions, smaller.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "roadfleet/campaign/campaign.h"
#include "roadfleet/consensus/consensus.h"
#include "roadfleet/consensus/fleet_consensus.h"
#include "roadfleet/pipeline/evaluation.h"
#include "roadfleet/pipeline/section_alignment.h"
#include "roadfleet/pipeline/section_report.h"
#include "roadfleet/pipeline/section_solver.h"

namespace roadfleet {
namespace {

CampaignSpec fast_mixed_fleet() {
  CampaignSpec c;
  c.campaign_id = "RG2";
  c.seed = 2;
  c.family = FleetFamily::mixed;
  c.vehicles = 16;
  c.passes_min = 1;
  c.passes_max = 3;
  c.road_length_m = 300;
  c.road_class = Iso8608Class::A;
  c.speed_mode = SpeedMode::constant;
  c.speed_min_mps = 20;
  c.speed_max_mps = 25;
  c.sample_rate_hz = 800;
  c.snr_power_ratio = 100;
  c.gnss.sigma_m = 2.4;
  c.gnss.tau_s = 11;
  c.gnss.rate_hz = 1;
  return c;
}

TEST(SectionRegistration, RoundOnesReferenceAmongSeveralVehiclesKeepsTheFleetTogether) {
  const Campaign c = generate_campaign(fast_mixed_fleet());
  const PipelineConfig config;
  PipelineConfig segmenting = config;
  SolveReport report;
  const auto by_section = segment_passes(c.network.network, c.passes, segmenting, report);
  const std::vector<PassSegment>& segs = by_section.at("R1/rev/2");
  ASSERT_GE(segs.size(), 6u);

  // The passes as the section solve prepares them, every vehicle the nominal truck at its
  // wheelbase, each pass's profile (mean of its axles) under it.
  std::vector<FleetPassInput> inputs;
  FleetConsensusOptions fco;
  fco.grid_spacing_m = config.grid_spacing_m;
  fco.inverse = inverse_options(config);
  for (const PassSegment& s : segs) {
    inputs.push_back({s.vehicle_id, s.model, s.dt_s, s.accel_mps2, s.pitch_rate_radps, s.front_chainage_m, s.wheelbase_m});
    fco.max_speed_mps = std::max(fco.max_speed_mps, s.max_speed_mps);
  }
  const FleetData data = prepare_fleet_data(inputs, fleet_data_options(inputs, fco, config.shortest_wavelength_m));
  std::vector<HalfCarParameters> nominal(data.vehicle_count());
  for (const FleetPassData& p : data.passes) {
    HalfCarParameters& n = nominal[p.vehicle];
    n = config.consensus.half_car_initial;
    n.D1_m = p.wheelbase_m / 2, n.D2_m = p.wheelbase_m / 2;  // Table 1: CG midway
  }
  const ConsensusResult profiles = evaluate_consensus(FleetObjective(data, config.consensus.objective), nominal);
  std::vector<std::vector<double>> each(segs.size());
  std::vector<std::size_t> samples, vehicle;
  std::vector<std::string> pass_id;
  for (std::size_t p = 0; p < segs.size(); ++p) {
    each[p] = pass_profile(profiles.profiles, p, true);
    samples.push_back(segs[p].accel_mps2.size());
    vehicle.push_back(data.passes[p].vehicle);
    pass_id.push_back(segs[p].pass_id);
  }
  std::map<std::string, const PassTruth*> truth_of;
  for (const PassTruth& t : c.pass_truths) truth_of[t.pass_id] = &t;
  // Each pass's chainage error left by the registration (map-matched error minus the
  // offset found), about the section's median (its datum): rms (m).
  const auto left_rms = [&](const SectionAlignment& a) {
    std::vector<double> left;
    for (std::size_t p = 0; p < segs.size(); ++p)
      left.push_back(chainage_error_m(segs[p].front_chainage_m, truth_of.at(segs[p].pass_id)->route_chainage_m,
                                      segs[p].first_sample) -
                     (a.passes[p].valid ? a.passes[p].offset_m + a.datum_offset_m : a.passes[p].offset_m));
    std::vector<double> sorted = left;
    std::sort(sorted.begin(), sorted.end());
    double sum2 = 0;
    for (double e : left) sum2 += std::pow(e - sorted[sorted.size() / 2], 2);
    return std::sqrt(sum2 / static_cast<double>(left.size()));
  };
  const double longest = left_rms(align_section(each, data.spacing_m, reference_candidates(samples, vehicle, pass_id, 1), config.alignment));
  const double chosen = left_rms(align_section(each, data.spacing_m, reference_candidates(samples, vehicle, pass_id, 4), config.alignment));
  std::printf("%zu passes: registration error rms %.3f m with the longest segment as round 1's reference, %.3f m chosen of 4\n",
              segs.size(), longest, chosen);
  // Measured: 2.80 m (the cars 6-7 m from the heavy vehicles) and 0.09 m.
  EXPECT_GT(longest, 1.0);
  EXPECT_LT(chosen, 0.2);
}

}  // namespace
}  // namespace roadfleet
