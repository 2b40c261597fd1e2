#pragma once
// Reader and writer of the `fleet-pass/1` CSV (docs/formats.md).
//
// Accepted input (everything else is a PassFormatError naming source, line and field):
//   line 1          `# fleet-pass/1` (trailing blanks / CR ignored)
//   `# key=value`   header lines; vehicle_id, model, start_utc required, each once;
//                   wheelbase_m optional, at most once (older files have none).
//                   Unknown keys are IGNORED (not kept: Pass has no place for them);
//                   a `#` line without `=` is a comment and ignored.
//   column header   exactly `t_s,accel_z_mps2,pitch_rate_radps,lat_deg,lon_deg,speed_mps`
//   data rows       6 fields each; blank lines are skipped.
// Field rules:
//   vehicle_id      non-empty, no whitespace, no ',' and no '@' (pass_id separator).
//   model           half_car | sprung_mass.
//   start_utc       ISO 8601 UTC `YYYY-MM-DDTHH:MM:SS[.fff…]Z` (only the `Z` form).
//   wheelbase_m     half-car D1 + D2 in metres, a number in [kMinPassWheelbase_m,
//                   kMaxPassWheelbase_m] (catches millimetres); only with model half_car.
//   numbers         decimal/scientific, finite, the whole field (leading '+' allowed).
//   t_s             strictly increasing; at least 2 samples. With tol = 1 µs + 1e-6·dt
//                   (1 µs covers the writer's rounding of t_s to 1 µs: each interval
//                   then errs by < 1 µs; 1e-6 relative the rest), every interval must be
//                   within tol of the median interval (so the error names the faulty
//                   row); dt = (t_last - t_first) / (n - 1). Rate 1/dt must lie in
//                   [100 Hz, 5 kHz] (± 0.1 %).
//   accel_z_mps2    required on every row.
//   pitch_rate      required on every row for half_car; must be empty for sprung_mass
//                   (the column itself is always present).
//   lat/lon/speed   all three or none; lat in [-90, 90], lon in [-180, 180], speed >= 0.
#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include "roadfleet/passfile/pass.h"

namespace roadfleet {

/// The column header line of `fleet-pass/1`.
inline constexpr const char* kPassCsvColumns = "t_s,accel_z_mps2,pitch_rate_radps,lat_deg,lon_deg,speed_mps";
inline constexpr const char* kPassCsvMagic = "# fleet-pass/1";
/// Accepted range of the optional `# wheelbase_m=` header (m).
inline constexpr double kMinPassWheelbase_m = 0.5;
inline constexpr double kMaxPassWheelbase_m = 30.0;

/// A malformed pass file. what() reads `<source>:<line>: <field>: <message>`
/// (line 0 when the problem is not tied to one line, e.g. the file cannot be opened).
class PassFormatError : public std::runtime_error {
 public:
  PassFormatError(std::string source, std::size_t line, std::string field, const std::string& message);
  const std::string& source() const { return source_; }
  std::size_t line() const { return line_; }
  const std::string& field() const { return field_; }

 private:
  std::string source_;
  std::size_t line_;
  std::string field_;
};

/// Parses a whole `fleet-pass/1` document; `source_name` prefixes error messages.
Pass parse_pass_csv(std::istream& in, const std::string& source_name);
/// Reads a file; throws PassFormatError (also when it cannot be opened).
Pass read_pass_csv(const std::filesystem::path& path);

/// Writes `pass` as `fleet-pass/1`: t_s with 6 decimals (1 µs), every other number in
/// the shortest form that round-trips the double exactly (std::to_chars); the
/// `# wheelbase_m=` header only when pass.wheelbase_m is set. Throws
/// std::invalid_argument if the Pass is inconsistent (column sizes, fix indices not
/// increasing or out of range, missing/extra pitch rate for the model, a wheelbase
/// outside the accepted range or on a sprung-mass pass).
void write_pass_csv(std::ostream& out, const Pass& pass);
void write_pass_csv(const std::filesystem::path& path, const Pass& pass);

/// One file of a directory that could not be read.
struct PassFileError {
  std::filesystem::path file;
  std::string message;
};

/// Reads every regular file `*.csv` (extension case-insensitive) directly in `dir`, in
/// file-name order. A bad file does not stop the others: its error is appended to
/// `*errors_out` (if given) and it is skipped. A file whose pass_id() repeats one
/// already read is also reported and skipped. Throws std::runtime_error only if `dir`
/// is not a readable directory.
std::vector<Pass> read_pass_directory(const std::filesystem::path& dir,
                                      std::vector<PassFileError>* errors_out = nullptr);

/// True if `s` is `YYYY-MM-DDTHH:MM:SS[.fraction]Z` with valid calendar fields
/// (second 60 allowed for leap seconds).
bool is_iso8601_utc(const std::string& s);

}  // namespace roadfleet
