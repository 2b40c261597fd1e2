#pragma once
// roadfleet::Pass (libs/passfile) <-> fleet::Pass (IDL), with chunking of long passes.
//
// Time: fleet::Pass carries start_utc (the pass's ISO 8601 start) and start_unix_ns of
// the chunk's first sample; sample k of a chunk is at start_unix_ns + k * sample_interval_s.
// Converting back, t_s[i] = (start_unix_ns(chunk 0) - unix_ns(start_utc)) / 1e9 + i * dt,
// i.e. the file's t_s up to its 1 us rounding (dt is the pass's nominal interval).
//
// Wheelbase: Pass::wheelbase_m (optional) travels as fleet::Pass::wheelbase_m, 0 when
// unknown; 0 and NaN read back as unknown, any other value must be a wheelbase the
// pass file accepts (kMinPassWheelbase_m..kMaxPassWheelbase_m) or the pass is rejected.
//
// Chunking (idl/roadfleet.idl): chunk c of count holds samples [c*N, min((c+1)*N, n)),
// repeats every header field, and its fixes' sample_index are relative to the chunk.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "roadfleet.h"  // fastddsgen types (fleet::Pass, ...)
#include "roadfleet/passfile/pass.h"
#include "roadfleet/store/unix_time.h"  // unix_now_ns()

namespace roadfleet::services {

/// A fleet::Pass (or chunk) that cannot be converted; what() says why (used as ack reason).
class PassConvertError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// `YYYY-MM-DDTHH:MM:SS[.fff]Z` -> Unix nanoseconds; throws PassConvertError otherwise.
std::int64_t utc_to_unix_ns(const std::string& iso8601);

/// Pass id used on the wire: Pass::pass_id() (`<vehicle_id>@<start_utc>`).
std::string dds_pass_id(const Pass& pass);

/// Splits `pass` into ceil(n / max_samples_per_chunk) chunks (one when it fits).
/// Throws std::invalid_argument if max_samples_per_chunk is 0 or the pass is empty.
std::vector<fleet::Pass> to_dds_chunks(const Pass& pass, const std::string& agent_id,
                                       std::size_t max_samples_per_chunk);

/// A complete (chunk_count == 1) fleet::Pass back to a Pass. Throws PassConvertError on
/// an unknown model, inconsistent sizes, fix indices out of range, a non-positive
/// interval, a malformed start_utc or a wheelbase out of range (or on a sprung mass).
Pass from_dds(const fleet::Pass& pass);

/// Largest chunk_count accepted (bounds the memory a malformed chunk can reserve).
inline constexpr std::uint32_t kMaxChunkCount = 10000;

/// What the reassembler may hold at once (fleet-solver config keys max_partial_passes,
/// max_partial_passes_per_vehicle, max_partial_bytes): incomplete passes come from the
/// network, so a sender that starts passes and never finishes them must not grow memory.
struct ReassemblyLimits {
  std::size_t max_partial_passes = 64;
  std::size_t max_partial_per_vehicle = 4;      ///< by the chunks' vehicle_id
  std::size_t max_partial_bytes = 256u << 20;   ///< sample payload held (8 bytes per value, 32 per fix)
};

/// A chunk the reassembler refused because a limit of ReassemblyLimits is reached; not a
/// verdict on the pass (nothing is acked: the agent resends it whole later).
class PartialPassesFull : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Payload bytes of a chunk as the reassembler counts them (8 per value, 32 per fix).
std::size_t chunk_payload_bytes(const fleet::Pass& chunk);

/// Reassembles chunks by pass_id (any arrival order; duplicates ignored), within limits.
class PassReassembler {
 public:
  PassReassembler() = default;
  explicit PassReassembler(ReassemblyLimits limits) : limits_(limits) {}

  struct Complete {
    std::string pass_id;
    fleet::Pass pass;  ///< all chunks concatenated, chunk_index 0, chunk_count 1
  };
  /// Adds one chunk; returns the whole pass when its last missing chunk arrived.
  /// Throws PassConvertError when the chunk contradicts the ones held for its pass_id
  /// (count, header fields) or has chunk_index >= chunk_count; the partial pass is dropped.
  /// Throws PartialPassesFull when a new partial pass would exceed max_partial_passes or
  /// max_partial_per_vehicle, or a chunk max_partial_bytes (that partial pass is dropped).
  std::optional<Complete> add(const fleet::Pass& chunk);
  /// Passes waiting for chunks.
  std::size_t pending() const { return partial_.size(); }
  /// Payload bytes held in partial passes.
  std::size_t pending_bytes() const { return bytes_; }
  /// Drops partial passes whose first chunk arrived more than `max_age` before `now`;
  /// returns their ids (the agent resends them whole).
  std::vector<std::string> expire(std::chrono::steady_clock::time_point now, std::chrono::seconds max_age);

 private:
  struct Partial {
    std::vector<std::optional<fleet::Pass>> chunks;
    std::size_t received = 0;
    std::size_t bytes = 0;
    std::string vehicle_id;
    std::chrono::steady_clock::time_point first_seen;
  };
  using PartialMap = std::map<std::string, Partial>;
  void drop(PartialMap::iterator it);

  ReassemblyLimits limits_;
  PartialMap partial_;
  std::map<std::string, std::size_t> per_vehicle_;
  std::size_t bytes_ = 0;
};

}  // namespace roadfleet::services
