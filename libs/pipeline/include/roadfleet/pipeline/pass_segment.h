#pragma once
// The part of one map-matched pass that covers one section plus margins: what every
// stage of the section solve works on (segment_pass in section_solver.h cuts them).
#include <cstddef>
#include <string>
#include <vector>

#include "roadfleet/vehicle/vehicle.h"

namespace roadfleet {

struct PassSegment {
  std::string pass_id;
  std::string vehicle_id;
  VehicleModel model = VehicleModel::half_car;
  std::string section_id;
  double dt_s = 0.0;
  std::size_t first_sample = 0;          ///< index of samples[0] in the pass
  std::vector<double> accel_mps2;        ///< body (CG) vertical acceleration
  std::vector<double> pitch_rate_radps;  ///< half-car only
  std::vector<double> front_chainage_m;  ///< road chainage of the front axle per sample, monotonic
  bool forward = true;                   ///< chainage grows with time
  double wheelbase_m = 0.0;              ///< half-car: rear axle placement (resolve_wheelbase, wheelbase.h)
  /// The wheelbase came from outside the data (vehicles.yaml, pipeline config, pass
  /// header: wheelbase.h is_given): the fleet's check reports it but never moves it.
  bool wheelbase_given = false;
  double max_speed_mps = 0.0;            ///< highest speed over the segment: band-limit cut-off
  double match_residual_rms_m = 0.0;     ///< map matching's along-road residual
};

}  // namespace roadfleet
