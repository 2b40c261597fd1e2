#pragma once
// One recorded drive of one vehicle: the in-memory form of a `fleet-pass/1` file
// (docs/formats.md). Samples are at a constant rate; GPS fixes are sparse and attached to
// the sample at which they were taken.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "roadfleet/vehicle/vehicle.h"

namespace roadfleet {

/// A GPS fix of the front axle, WGS84, taken at sample `sample_index`.
struct GpsFix {
  std::size_t sample_index = 0;
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double speed_mps = 0.0;
};

struct Pass {
  std::string vehicle_id;
  VehicleModel model = VehicleModel::half_car;
  std::string start_utc;               ///< ISO 8601, e.g. 2026-12-01T10:00:00Z
  /// Half-car wheelbase D1 + D2 (m) as the recording vehicle knows it (header
  /// `# wheelbase_m=`); absent when unknown. Where the pipeline takes a vehicle's
  /// wheelbase from, in order, is documented at resolve_wheelbase (pipeline/wheelbase.h).
  std::optional<double> wheelbase_m;
  std::vector<double> t_s;             ///< seconds from start_utc, strictly increasing
  std::vector<double> accel_z_mps2;    ///< body vertical acceleration at the CG, up +
  std::vector<double> pitch_rate_radps;///< nose-up +; empty for sprung_mass
  std::vector<GpsFix> fixes;           ///< in sample order

  /// Stable identity of a pass: vehicle and start time.
  std::string pass_id() const { return vehicle_id + "@" + start_utc; }
  std::size_t size() const { return t_s.size(); }
  /// From the first two samples; the reader has checked the rate is constant.
  double sample_interval_s() const { return t_s.size() > 1 ? t_s[1] - t_s[0] : 0.0; }
};

}  // namespace roadfleet
