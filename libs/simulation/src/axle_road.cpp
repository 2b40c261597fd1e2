#include "roadfleet/simulation/axle_road.h"

#include <stdexcept>

namespace roadfleet {

AxleRoadInputs road_under_axles(const std::function<double(double)>& road, std::span<const double> front_chainage_m,
                                double wheelbase_m, int direction) {
  if (direction != 1 && direction != -1) throw std::invalid_argument("road_under_axles: direction must be +1 or -1");
  AxleRoadInputs in;
  in.axle1_m.reserve(front_chainage_m.size());
  in.axle2_m.reserve(front_chainage_m.size());
  for (double c : front_chainage_m) {
    in.axle1_m.push_back(road(c));
    in.axle2_m.push_back(road(c - direction * wheelbase_m));
  }
  return in;
}

std::vector<double> chainage_from_speed(std::span<const double> speed_mps, double dt_s, double start_m,
                                        int direction) {
  std::vector<double> c(speed_mps.size());
  double s = start_m;
  for (std::size_t i = 0; i < speed_mps.size(); ++i) {
    if (i > 0) s += direction * 0.5 * dt_s * (speed_mps[i - 1] + speed_mps[i]);
    c[i] = s;
  }
  return c;
}

}  // namespace roadfleet
