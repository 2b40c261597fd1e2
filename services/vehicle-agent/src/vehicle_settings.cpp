#include "roadfleet/vehicle_agent/vehicle_settings.h"

#include <cstdio>
#include <stdexcept>

#include "roadfleet/passfile/pass_csv.h"

namespace roadfleet::services {

void validate(const VehicleSettings& s, const std::string& source) {
  if (s.wheelbase_m && !(*s.wheelbase_m >= kMinPassWheelbase_m && *s.wheelbase_m <= kMaxPassWheelbase_m)) {
    char msg[160];
    std::snprintf(msg, sizeof msg, ": vehicle_agent.wheelbase_m: expected metres in [%g, %g] (0: unknown), got %g",
                  kMinPassWheelbase_m, kMaxPassWheelbase_m, *s.wheelbase_m);
    throw std::invalid_argument(source + msg);
  }
}

std::string apply_vehicle_settings(const VehicleSettings& s, Pass& pass) {
  if (!s.wheelbase_m || pass.model != VehicleModel::half_car) return {};
  std::string note;
  if (pass.wheelbase_m && *pass.wheelbase_m != *s.wheelbase_m) {
    char msg[160];
    std::snprintf(msg, sizeof msg, "wheelbase %.3f m of the source replaced by the configured %.3f m",
                  *pass.wheelbase_m, *s.wheelbase_m);
    note = pass.pass_id() + ": " + msg;
  }
  pass.wheelbase_m = s.wheelbase_m;
  return note;
}

}  // namespace roadfleet::services
