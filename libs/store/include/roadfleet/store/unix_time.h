#pragma once
// Wall-clock time as the store and the DDS types carry it (`updated_unix_ns`,
// `created_unix_ns`, ...): signed nanoseconds since the Unix epoch, UTC.
#include <chrono>
#include <cstdint>
#include <ctime>
#include <string>

namespace roadfleet {

/// Wall clock now (std::chrono::system_clock), Unix nanoseconds.
inline std::int64_t unix_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

/// `unix_ns` (whole seconds) formatted in UTC with strftime's `format`, e.g.
/// "%Y-%m-%dT%H:%M:%SZ" (ISO 8601) or "%d/%b/%Y" (the DATE of an ERD file).
inline std::string format_utc(std::int64_t unix_ns, const char* format) {
  const std::time_t t = static_cast<std::time_t>(unix_ns / 1000000000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[64];
  return std::string(b, std::strftime(b, sizeof b, format, &tm));
}

}  // namespace roadfleet
