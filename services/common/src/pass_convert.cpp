#include "roadfleet/services/pass_convert.h"

#include <algorithm>
#include <cmath>
#include <ctime>

#include "roadfleet/passfile/pass_kinematics.h"
#include "roadfleet/passfile/pass_csv.h"

namespace roadfleet::services {

std::int64_t utc_to_unix_ns(const std::string& s) {
  if (!is_iso8601_utc(s)) throw PassConvertError("start_utc '" + s + "' is not YYYY-MM-DDTHH:MM:SS[.f]Z");
  std::tm tm{};
  tm.tm_year = std::stoi(s.substr(0, 4)) - 1900;
  tm.tm_mon = std::stoi(s.substr(5, 2)) - 1;
  tm.tm_mday = std::stoi(s.substr(8, 2));
  tm.tm_hour = std::stoi(s.substr(11, 2));
  tm.tm_min = std::stoi(s.substr(14, 2));
  tm.tm_sec = std::stoi(s.substr(17, 2));
  std::int64_t ns = static_cast<std::int64_t>(timegm(&tm)) * 1'000'000'000LL;
  if (s.size() > 20 && s[19] == '.') {
    const std::string frac = s.substr(20, s.size() - 21);
    std::int64_t scale = 100'000'000LL;
    for (char c : frac) {
      if (scale == 0) break;
      ns += (c - '0') * scale;
      scale /= 10;
    }
  }
  return ns;
}

std::string dds_pass_id(const Pass& pass) { return pass.pass_id(); }

std::vector<fleet::Pass> to_dds_chunks(const Pass& pass, const std::string& agent_id, std::size_t max_samples) {
  if (max_samples == 0) throw std::invalid_argument("to_dds_chunks: max_samples_per_chunk must be > 0");
  const std::size_t n = pass.size();
  if (n == 0 || pass.accel_z_mps2.size() != n) throw std::invalid_argument("to_dds_chunks: empty or inconsistent pass");
  const double dt = nominal_sample_interval_s(pass);
  const std::int64_t start_ns = utc_to_unix_ns(pass.start_utc) + std::llround(pass.t_s.front() * 1e9);
  const std::size_t count = (n + max_samples - 1) / max_samples;
  const bool pitch = pass.model == VehicleModel::half_car;
  std::vector<fleet::Pass> out(count);
  std::size_t f = 0;
  for (std::size_t c = 0; c < count; ++c) {
    const std::size_t lo = c * max_samples, hi = std::min(n, lo + max_samples);
    fleet::Pass& p = out[c];
    p.pass_id(dds_pass_id(pass));
    p.vehicle_id(pass.vehicle_id);
    p.agent_id(agent_id);
    p.model(std::string(to_string(pass.model)));
    p.wheelbase_m(pass.wheelbase_m.value_or(0.0));
    p.start_utc(pass.start_utc);
    p.start_unix_ns(start_ns + std::llround(static_cast<double>(lo) * dt * 1e9));
    p.sample_interval_s(dt);
    p.accel_z_mps2(std::vector<double>(pass.accel_z_mps2.begin() + lo, pass.accel_z_mps2.begin() + hi));
    if (pitch && pass.pitch_rate_radps.size() == n)
      p.pitch_rate_radps(std::vector<double>(pass.pitch_rate_radps.begin() + lo, pass.pitch_rate_radps.begin() + hi));
    std::vector<fleet::GpsFix> fixes;
    while (f < pass.fixes.size() && pass.fixes[f].sample_index < hi) {
      const GpsFix& g = pass.fixes[f++];
      if (g.sample_index < lo) continue;
      fleet::GpsFix x;
      x.sample_index(static_cast<std::uint32_t>(g.sample_index - lo));
      x.lat_deg(g.lat_deg);
      x.lon_deg(g.lon_deg);
      x.speed_mps(g.speed_mps);
      fixes.push_back(x);
    }
    p.fixes(std::move(fixes));
    p.chunk_index(static_cast<std::uint32_t>(c));
    p.chunk_count(static_cast<std::uint32_t>(count));
  }
  return out;
}

Pass from_dds(const fleet::Pass& p) {
  if (p.chunk_count() != 1) throw PassConvertError("pass is a chunk (" + std::to_string(p.chunk_count()) + " chunks)");
  Pass out;
  out.vehicle_id = p.vehicle_id();
  if (out.vehicle_id.empty()) throw PassConvertError("vehicle_id is empty");
  const auto model = parse_vehicle_model(p.model());
  if (!model) throw PassConvertError("model '" + p.model() + "' is not half_car or sprung_mass");
  out.model = *model;
  out.start_utc = p.start_utc();
  if (const double w = p.wheelbase_m(); w != 0.0 && !std::isnan(w)) {
    if (out.model != VehicleModel::half_car) throw PassConvertError("sprung_mass pass carries a wheelbase");
    if (!(w >= kMinPassWheelbase_m && w <= kMaxPassWheelbase_m))
      throw PassConvertError("wheelbase_m " + std::to_string(w) + " outside [" + std::to_string(kMinPassWheelbase_m) +
                             ", " + std::to_string(kMaxPassWheelbase_m) + "] m");
    out.wheelbase_m = w;
  }
  const std::int64_t utc_ns = utc_to_unix_ns(p.start_utc());
  const double dt = p.sample_interval_s();
  if (!(dt > 0.0) || !std::isfinite(dt)) throw PassConvertError("sample_interval_s must be > 0");
  const std::size_t n = p.accel_z_mps2().size();
  if (n < 2) throw PassConvertError("fewer than 2 samples");
  if (out.model == VehicleModel::half_car && p.pitch_rate_radps().size() != n)
    throw PassConvertError("half_car pass has " + std::to_string(p.pitch_rate_radps().size()) +
                           " pitch-rate samples for " + std::to_string(n) + " accelerations");
  if (out.model == VehicleModel::sprung_mass && !p.pitch_rate_radps().empty())
    throw PassConvertError("sprung_mass pass carries pitch rates");
  const double t0 = static_cast<double>(p.start_unix_ns() - utc_ns) * 1e-9;
  out.t_s.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.t_s[i] = t0 + static_cast<double>(i) * dt;
  out.accel_z_mps2 = p.accel_z_mps2();
  out.pitch_rate_radps = p.pitch_rate_radps();
  std::size_t prev = 0;
  for (std::size_t k = 0; k < p.fixes().size(); ++k) {
    const fleet::GpsFix& g = p.fixes()[k];
    if (g.sample_index() >= n) throw PassConvertError("fix " + std::to_string(k) + " sample_index out of range");
    if (k > 0 && g.sample_index() <= prev) throw PassConvertError("fix sample indices not increasing");
    prev = g.sample_index();
    out.fixes.push_back({g.sample_index(), g.lat_deg(), g.lon_deg(), g.speed_mps()});
  }
  return out;
}

namespace {
bool same_header(const fleet::Pass& a, const fleet::Pass& b) {
  const bool same_wheelbase =
      a.wheelbase_m() == b.wheelbase_m() || (std::isnan(a.wheelbase_m()) && std::isnan(b.wheelbase_m()));
  return a.vehicle_id() == b.vehicle_id() && a.model() == b.model() && a.start_utc() == b.start_utc() && same_wheelbase &&
         a.sample_interval_s() == b.sample_interval_s() && a.chunk_count() == b.chunk_count();
}
}  // namespace

std::size_t chunk_payload_bytes(const fleet::Pass& c) {
  return 8 * (c.accel_z_mps2().size() + c.pitch_rate_radps().size()) + 32 * c.fixes().size();
}

void PassReassembler::drop(PartialMap::iterator it) {
  bytes_ -= it->second.bytes;
  if (auto v = per_vehicle_.find(it->second.vehicle_id); v != per_vehicle_.end() && --v->second == 0)
    per_vehicle_.erase(v);
  partial_.erase(it);
}

std::optional<PassReassembler::Complete> PassReassembler::add(const fleet::Pass& chunk) {
  const std::string& id = chunk.pass_id();
  if (id.empty()) throw PassConvertError("pass_id is empty");
  const std::uint32_t count = chunk.chunk_count();
  if (count == 0) throw PassConvertError("chunk_count is 0");
  if (count > kMaxChunkCount)
    throw PassConvertError("chunk_count " + std::to_string(count) + " above " + std::to_string(kMaxChunkCount));
  if (chunk.chunk_index() >= count)
    throw PassConvertError("chunk_index " + std::to_string(chunk.chunk_index()) + " >= chunk_count " +
                           std::to_string(count));
  if (count == 1) {
    if (auto it = partial_.find(id); it != partial_.end()) drop(it);
    return Complete{id, chunk};
  }
  const std::size_t chunk_bytes = chunk_payload_bytes(chunk);
  auto it = partial_.find(id);
  if (it == partial_.end()) {
    if (partial_.size() >= limits_.max_partial_passes)
      throw PartialPassesFull(std::to_string(partial_.size()) + " partial passes held (max_partial_passes " +
                              std::to_string(limits_.max_partial_passes) + ")");
    if (auto v = per_vehicle_.find(chunk.vehicle_id());
        v != per_vehicle_.end() && v->second >= limits_.max_partial_per_vehicle)
      throw PartialPassesFull(std::to_string(v->second) + " partial passes of vehicle '" + chunk.vehicle_id() +
                              "' held (max_partial_passes_per_vehicle " +
                              std::to_string(limits_.max_partial_per_vehicle) + ")");
    it = partial_.try_emplace(id).first;
    it->second.chunks.resize(count);
    it->second.vehicle_id = chunk.vehicle_id();
    it->second.first_seen = std::chrono::steady_clock::now();
    ++per_vehicle_[chunk.vehicle_id()];
  }
  Partial& part = it->second;
  {
    const fleet::Pass* ref = nullptr;
    for (const auto& c : part.chunks)
      if (c) ref = &*c;
    if (part.chunks.size() != count || (ref && !same_header(*ref, chunk))) {
      drop(it);
      throw PassConvertError("chunk " + std::to_string(chunk.chunk_index()) + " contradicts earlier chunks of " + id);
    }
  }
  auto& slot = part.chunks[chunk.chunk_index()];
  if (slot) return std::nullopt;  // duplicate
  if (bytes_ + chunk_bytes > limits_.max_partial_bytes) {
    const std::string held = std::to_string(bytes_);
    drop(it);
    throw PartialPassesFull(held + " bytes held in partial passes, chunk of " + std::to_string(chunk_bytes) +
                            " bytes would exceed max_partial_bytes " + std::to_string(limits_.max_partial_bytes));
  }
  slot = chunk;
  part.bytes += chunk_bytes;
  bytes_ += chunk_bytes;
  if (++part.received < count) return std::nullopt;

  Complete done{id, *part.chunks[0]};
  fleet::Pass& p = done.pass;
  std::vector<double> a, q;
  std::vector<fleet::GpsFix> fixes;
  for (const auto& c : part.chunks) {
    const std::size_t offset = a.size();
    a.insert(a.end(), c->accel_z_mps2().begin(), c->accel_z_mps2().end());
    q.insert(q.end(), c->pitch_rate_radps().begin(), c->pitch_rate_radps().end());
    for (fleet::GpsFix g : c->fixes()) {
      g.sample_index(static_cast<std::uint32_t>(g.sample_index() + offset));
      fixes.push_back(g);
    }
  }
  p.accel_z_mps2(std::move(a));
  p.pitch_rate_radps(std::move(q));
  p.fixes(std::move(fixes));
  p.chunk_index(0);
  p.chunk_count(1);
  drop(it);
  return done;
}

std::vector<std::string> PassReassembler::expire(std::chrono::steady_clock::time_point now,
                                                 std::chrono::seconds max_age) {
  std::vector<std::string> out;
  for (auto it = partial_.begin(); it != partial_.end();) {
    if (now - it->second.first_seen > max_age) {
      out.push_back(it->first);
      drop(it++);
    } else {
      ++it;
    }
  }
  return out;
}

}  // namespace roadfleet::services
