#pragma once
// The campaign matrix: the ranges every axis of a campaign is drawn from, and the seeds
// to tune on and to report on (disjoint sets: docs/accuracy.md "judge on campaigns the code was
// not tuned on"). config/studies/campaign_matrix.yaml is the project's matrix.
//
// draw_campaign(matrix, seed) draws, from std::mt19937_64 seeded by the seed, in this
// order: family (by weight), vehicles (log-uniform integer in [min, max]), road class
// (uniform over the list), road length (uniform, rounded to whole sections), turn (uniform), network (Bernoulli),
// speed mode (by weight), speed band, sensor SNR and sample rate (uniform over the lists),
// GNSS rate (list), error kind (Bernoulli), sigma (log-uniform), tau (log-uniform).
// Speed band: stop_and_go uses stop_and_go_speed_mps as it is; constant and varying draw
// min ~ U(lo, hi - min_speed_band_mps) and max ~ U(min + min_speed_band_mps, hi) inside
// speed_mps = [lo, hi]. The same seed always gives the same campaign.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "roadfleet/campaign/campaign.h"

namespace roadfleet {

struct Interval {
  double min = 0.0, max = 0.0;
};

struct CampaignMatrixSpec {
  std::vector<std::pair<FleetFamily, double>> families{{FleetFamily::paper_table4, 1.0}};  ///< (family, weight)
  Interval vehicles{3, 30};
  Interval passes_per_vehicle{1, 4};
  double reverse_probability = 0.5;
  std::vector<Iso8608Class> road_classes{Iso8608Class::A, Iso8608Class::B, Iso8608Class::C, Iso8608Class::D};
  Interval road_length_m{400, 800};
  Interval turn_deg{-90, 90};
  double network_probability = 0.0;
  Interval second_road_length_m{200, 300};
  double branch_road_length_m = 200.0;
  double section_length_m = 100.0;
  std::vector<std::pair<SpeedMode, double>> speed_modes{{SpeedMode::varying, 1.0}};
  Interval speed_mps{8, 25};
  double min_speed_band_mps = 4.0;
  Interval stop_and_go_speed_mps{5, 25};
  std::vector<double> snr_power_ratios{10, 30, 100, 300, 1000};
  std::vector<double> sample_rates_hz{500, 1000};
  std::vector<double> gnss_rates_hz{1, 2, 5, 10};
  double gauss_markov_probability = 0.75;
  Interval gnss_sigma_m{0.5, 5.0};
  Interval gnss_tau_s{1.0, 60.0};
  double gnss_speed_error_mps = 0.05;
  std::vector<std::uint64_t> tuning_seeds, heldout_seeds;
};

/// Reads the `campaign_matrix:` map of a YAML file (every key optional, defaults above;
/// unknown keys, bad values or overlapping tuning/held-out seeds are std::runtime_error
/// naming the file and key). Seeds are lists of integers or "a-b" ranges.
CampaignMatrixSpec load_campaign_matrix(const std::filesystem::path& path);

/// One campaign of the matrix (header comment); campaign_id "S<seed>".
CampaignSpec draw_campaign(const CampaignMatrixSpec& matrix, std::uint64_t seed);

}  // namespace roadfleet
