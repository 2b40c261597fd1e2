#pragma once
// Wall-clock time as the store and the DDS types carry it (`updated_unix_ns`,
// `created_unix_ns`, ...): signed nanoseconds since the Unix epoch, UTC.
#include <chrono>
#include <cstdint>

namespace roadfleet {

/// Wall clock now (std::chrono::system_clock), Unix nanoseconds.
inline std::int64_t unix_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace roadfleet
