#pragma once
// Checks a reassembled pass before the fleet-solver accepts it. The reason returned is
// sent in the PassAck, so it names the field and the value.
#include <cstddef>
#include <map>
#include <string>

#include "roadfleet.h"  // fleet::Pass (one fleet/passes sample)
#include "roadfleet/passfile/pass.h"

namespace roadfleet::services {

struct PassLimits {
  double min_rate_hz = 100.0;      ///< fleet-pass/1 (docs/formats.md): 100 Hz .. 5 kHz
  double max_rate_hz = 5000.0;
  std::size_t min_samples = 100;
  std::size_t max_samples = 10'000'000;
  std::size_t min_fixes = 5;       ///< map matching needs this many (PipelineConfig.map_matching.min_fixes)
  /// Largest fleet/passes sample (one chunk), in samples per array; the agents send at most
  /// vehicle_agent.max_chunk_samples (60 000). Fast DDS delivers samples of any size (the
  /// QoS profiles set no limit, docs/topics.md), so this is where a 100 MB sample stops.
  std::size_t max_chunk_samples = 1'000'000;
};

/// Empty string when one fleet/passes sample (a chunk) is small enough to be queued for
/// reassembly, else why not. O(1): it only looks at the sizes (listener thread).
std::string validate_chunk_size(const fleet::Pass& chunk, const PassLimits& limits);

/// Empty string when the pass is acceptable, else why not: vehicle id, sizes, rate,
/// non-finite samples, fixes (count, order, range), and the model against `known_models`
/// (vehicles whose model is already known to the solver).
std::string validate_pass(const Pass& pass, const PassLimits& limits,
                          const std::map<std::string, VehicleModel, std::less<>>& known_models);

}  // namespace roadfleet::services
