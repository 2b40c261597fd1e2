#include "roadfleet/pipeline/calibration_book.h"

#include <algorithm>

#include <Eigen/Core>

#include "roadfleet/consensus/consensus.h"

namespace roadfleet {
namespace {

std::vector<double> merge_vector(const Vehicle& v) {
  if (const auto* hc = std::get_if<HalfCarParameters>(&v.parameters)) {
    const auto g = half_car_groups(*hc);
    std::vector<double> out(g.data(), g.data() + g.size());
    out.push_back(hc->ms_kg);
    out.push_back(hc->wheelbase_m());
    return out;
  }
  const auto& sm = std::get<SprungMassParameters>(v.parameters);
  return {sm.m_kg / sm.k_N_per_m};
}

Vehicle from_merge_vector(const std::string& id, VehicleModel model, const std::vector<double>& x) {
  Vehicle v;
  v.vehicle_id = id;
  if (model == VehicleModel::half_car) {
    const Eigen::Map<const Eigen::VectorXd> g(x.data(), kHalfCarGroupCount);
    v.parameters = half_car_from_groups(g, x[kHalfCarGroupCount + 1], x[kHalfCarGroupCount]);
  } else {
    v.parameters = SprungMassParameters{x[0], 1.0};
  }
  return v;
}

}  // namespace

CalibrationBook::CalibrationBook(std::size_t calibrate_sections, CalibrationMerge merge)
    : calibrate_sections_(std::max<std::size_t>(1, calibrate_sections)), merge_(merge) {}

CalibrationBook make_calibration_book(const PipelineConfig& config) {
  return CalibrationBook(config.calibrate_sections, config.calibration_merge);
}

void CalibrationBook::add_known(const Vehicle& vehicle) {
  Entry e;
  e.calibration.vehicle_id = vehicle.vehicle_id;
  e.calibration.model = vehicle.model();
  e.calibration.parameters = vehicle;
  e.calibration.known = true;
  entries_[vehicle.vehicle_id] = std::move(e);
}

void CalibrationBook::forget(std::string_view vehicle_id) {
  const auto it = entries_.find(vehicle_id);
  if (it != entries_.end() && !it->second.calibration.known) entries_.erase(it);
}

void CalibrationBook::update(const VehicleCalibration& estimate) {
  auto it = entries_.find(estimate.vehicle_id);
  if (it != entries_.end() && it->second.calibration.known) return;
  const std::vector<double> x = merge_vector(estimate.parameters);
  if (it == entries_.end() || it->second.calibration.model != estimate.model || it->second.sum.size() != x.size() ||
      it->second.calibration.n_sections == 0 || estimate.replaces_entry) {
    Entry e;
    e.calibration = estimate;
    e.calibration.n_sections = 0;
    e.calibration.known = false;
    e.calibration.replaces_entry = false;
    e.sum.assign(x.size(), 0.0);
    it = entries_.insert_or_assign(estimate.vehicle_id, std::move(e)).first;
  }
  Entry& e = it->second;
  if (merge_ == CalibrationMerge::running_mean)
    for (std::size_t i = 0; i < x.size(); ++i) e.sum[i] += x[i];
  else
    e.sum = x;
  ++e.calibration.n_sections;
  std::vector<double> mean = e.sum;
  if (merge_ == CalibrationMerge::running_mean)
    for (double& m : mean) m /= static_cast<double>(e.calibration.n_sections);
  e.calibration.parameters = from_merge_vector(estimate.vehicle_id, estimate.model, mean);
  e.calibration.objective = estimate.objective;
}

void CalibrationBook::set(const VehicleCalibration& calibration) {
  Entry e;
  e.calibration = calibration;
  if (!calibration.known && calibration.n_sections > 0) {
    e.sum = merge_vector(calibration.parameters);
    if (merge_ == CalibrationMerge::running_mean)
      for (double& s : e.sum) s *= static_cast<double>(calibration.n_sections);
  }
  entries_[calibration.vehicle_id] = std::move(e);
}

const VehicleCalibration* CalibrationBook::find(std::string_view vehicle_id) const {
  const auto it = entries_.find(vehicle_id);
  return it == entries_.end() ? nullptr : &it->second.calibration;
}

bool CalibrationBook::is_calibrated(std::string_view vehicle_id) const {
  const VehicleCalibration* c = find(vehicle_id);
  return c && (c->known || c->n_sections >= calibrate_sections_);
}

std::vector<VehicleCalibration> CalibrationBook::all() const {
  std::vector<VehicleCalibration> out;
  for (const auto& [id, e] : entries_) out.push_back(e.calibration);
  return out;
}

std::vector<VehicleCalibration> merge_calibrations(CalibrationBook& book,
                                                   std::span<const VehicleCalibration> estimates) {
  std::vector<VehicleCalibration> merged;
  for (const auto& c : estimates) {
    book.update(c);
    if (const auto* m = book.find(c.vehicle_id)) merged.push_back(*m);
  }
  return merged;
}

}  // namespace roadfleet
