#pragma once
// What the pipeline knows of each vehicle's parameters, carried from section to section.
//
// The consensus of one section estimates the parameters of its uncalibrated vehicles;
// the book merges those estimates over sections (CalibrationMerge). A vehicle counts as
// calibrated once it is known (operator-given) or `calibrate_sections` consensus
// sections contributed; calibrated vehicles anchor later consensus solves or take the
// fast path (section_eligibility.h).
//
// Merge arithmetic (running_mean), for the merge vector x of one estimate:
//   half-car     x = (log groups g_1..g_G of half_car_groups, ms, D1 + D2)
//   sprung mass  x = (m/k)
//   after n estimates: x_bar = (1/n) sum x_i, i.e. the geometric mean of each
//   scale-free group (the common scale of a half-car is not identifiable, every ratio is).
// `latest` replaces x_bar by the newest estimate but still counts the sections.
#include <cstddef>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "roadfleet/pipeline/pipeline_config.h"
#include "roadfleet/vehicle/vehicle.h"

namespace roadfleet {

/// Calibration of one vehicle as known to the pipeline.
struct VehicleCalibration {
  std::string vehicle_id;
  VehicleModel model = VehicleModel::half_car;
  /// Half-car: ms is the consensus' reference mass (the common scale is not identifiable,
  /// every ratio is); sprung mass: (m/k, 1) unless given by the operator.
  Vehicle parameters;
  std::size_t n_sections = 0;   ///< sections whose consensus contributed
  double objective = 0.0;       ///< consensus J of the latest contributing section
  bool known = false;           ///< given by the operator: fixed, never refined
  /// An estimate only: the section's search also started from the book's entry and ended
  /// at a higher cost there, so the entry is replaced by this estimate, not averaged with it
  /// (update; its section count starts again at 1).
  bool replaces_entry = false;
};

/// Calibrations carried across sections. Not thread-safe: callers that share a book
/// between threads lock around it (or solve against a copy and merge afterwards).
class CalibrationBook {
 public:
  explicit CalibrationBook(std::size_t calibrate_sections = 1, CalibrationMerge merge = CalibrationMerge::running_mean);

  /// Operator-supplied parameters (vehicles.yaml): fixed, calibrated at once.
  void add_known(const Vehicle& vehicle);
  /// Merges the estimate of one section (n_sections of `estimate` is ignored; the book
  /// counts). An estimate of another model than the entry's starts the entry afresh;
  /// known vehicles are never changed.
  void update(const VehicleCalibration& estimate);
  /// Replaces an entry as is (restoring a saved book, e.g. from the profile store).
  void set(const VehicleCalibration& calibration);
  /// Drops an estimated (not known) entry: its estimates were made with a wheelbase since
  /// corrected (fleet_wheelbase.h), so they are not merged with later ones.
  void forget(std::string_view vehicle_id);

  const VehicleCalibration* find(std::string_view vehicle_id) const;
  /// Known, or calibrate_sections() estimates merged.
  bool is_calibrated(std::string_view vehicle_id) const;
  /// Every entry, by vehicle id.
  std::vector<VehicleCalibration> all() const;
  std::size_t size() const { return entries_.size(); }
  std::size_t calibrate_sections() const { return calibrate_sections_; }
  CalibrationMerge merge() const { return merge_; }

 private:
  struct Entry {
    VehicleCalibration calibration;
    std::vector<double> sum;  // running_mean: sum of the merge vectors; latest: the newest
  };
  std::size_t calibrate_sections_;
  CalibrationMerge merge_;
  std::map<std::string, Entry, std::less<>> entries_;
};

/// A book with config.calibrate_sections and config.calibration_merge.
CalibrationBook make_calibration_book(const PipelineConfig& config);

/// Merges a section's estimates (SectionResult::calibrations) into the book; returns the
/// merged entries of those vehicles (what a service publishes), in the estimates' order.
std::vector<VehicleCalibration> merge_calibrations(CalibrationBook& book,
                                                   std::span<const VehicleCalibration> estimates);

}  // namespace roadfleet
