#include "roadfleet/fleet_solver/pass_validation.h"

#include <cmath>
#include <sstream>
#include <utility>

namespace roadfleet::services {

std::string validate_chunk_size(const fleet::Pass& c, const PassLimits& lim) {
  const auto check = [&](const char* field, std::size_t n) -> std::string {
    if (n <= lim.max_chunk_samples) return {};
    return std::string(field) + ": " + std::to_string(n) + " values in one chunk, at most " +
           std::to_string(lim.max_chunk_samples) + " (fleet_solver.max_chunk_samples)";
  };
  if (auto r = check("accel_z_mps2", c.accel_z_mps2().size()); !r.empty()) return r;
  if (auto r = check("pitch_rate_radps", c.pitch_rate_radps().size()); !r.empty()) return r;
  if (auto r = check("fixes", c.fixes().size()); !r.empty()) return r;
  // Ids, model and start_utc are short; a PassAck's key (pass_id) cannot exceed 255 bytes
  // in Fast DDS 2.9 (keys are serialized into a fixed buffer), so longer ids are refused here.
  constexpr std::size_t kMaxTextBytes = 200;
  for (const auto& [field, text] : {std::pair<const char*, const std::string*>{"pass_id", &c.pass_id()},
                                    {"vehicle_id", &c.vehicle_id()}, {"agent_id", &c.agent_id()},
                                    {"model", &c.model()}, {"start_utc", &c.start_utc()}})
    if (text->size() > kMaxTextBytes)
      return std::string(field) + ": " + std::to_string(text->size()) + " bytes, at most " + std::to_string(kMaxTextBytes);
  return {};
}

std::string validate_pass(const Pass& p, const PassLimits& lim,
                          const std::map<std::string, VehicleModel, std::less<>>& known_models) {
  std::ostringstream os;
  if (p.vehicle_id.empty()) return "vehicle_id: empty";
  for (char c : p.vehicle_id)
    if (std::isspace(static_cast<unsigned char>(c)) || c == ',' || c == '@')
      return "vehicle_id '" + p.vehicle_id + "': must not contain whitespace, ',' or '@'";
  const std::size_t n = p.accel_z_mps2.size();
  if (n < lim.min_samples || n > lim.max_samples) {
    os << "accel_z_mps2: " << n << " samples, expected " << lim.min_samples << ".." << lim.max_samples;
    return os.str();
  }
  if (p.t_s.size() != n) return "t_s: size differs from accel_z_mps2";
  if (p.model == VehicleModel::half_car && p.pitch_rate_radps.size() != n) return "pitch_rate_radps: size differs";
  if (p.model == VehicleModel::sprung_mass && !p.pitch_rate_radps.empty())
    return "pitch_rate_radps: must be empty for sprung_mass";
  const double dt = (p.t_s.back() - p.t_s.front()) / static_cast<double>(n - 1);
  const double rate = dt > 0 ? 1.0 / dt : 0.0;
  if (!(rate >= lim.min_rate_hz * 0.999 && rate <= lim.max_rate_hz * 1.001)) {
    os << "sample rate " << rate << " Hz outside " << lim.min_rate_hz << ".." << lim.max_rate_hz << " Hz";
    return os.str();
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(p.accel_z_mps2[i])) return "accel_z_mps2[" + std::to_string(i) + "]: not finite";
    if (!p.pitch_rate_radps.empty() && !std::isfinite(p.pitch_rate_radps[i]))
      return "pitch_rate_radps[" + std::to_string(i) + "]: not finite";
  }
  if (p.fixes.size() < lim.min_fixes) {
    os << "fixes: " << p.fixes.size() << " GPS fixes, at least " << lim.min_fixes << " needed";
    return os.str();
  }
  for (std::size_t k = 0; k < p.fixes.size(); ++k) {
    const GpsFix& f = p.fixes[k];
    if (f.sample_index >= n || (k > 0 && f.sample_index <= p.fixes[k - 1].sample_index))
      return "fixes[" + std::to_string(k) + "]: sample_index out of order or range";
    if (!(std::abs(f.lat_deg) <= 90.0) || !(std::abs(f.lon_deg) <= 180.0))
      return "fixes[" + std::to_string(k) + "]: lat/lon out of range";
    if (!(f.speed_mps >= 0.0) || !std::isfinite(f.speed_mps))
      return "fixes[" + std::to_string(k) + "]: speed_mps must be finite and >= 0";
  }
  if (auto it = known_models.find(p.vehicle_id); it != known_models.end() && it->second != p.model)
    return "model: vehicle " + p.vehicle_id + " is known as " + std::string(to_string(it->second)) + ", pass says " +
           std::string(to_string(p.model));
  return {};
}

}  // namespace roadfleet::services
