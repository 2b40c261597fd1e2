#pragma once
// ERD files: the profile format of UMTRI's RoadRuf and of ProVAL (Sayers & Karamihas, "ERD
// file format for storage and analysis of road profiles", RoadRuf Reference Manual
// Appendix A, UMTRI). Text form, one file holding a header and the data:
//
//   ERDFILEV2.00
//         1,   2001,     -1,      1,      5,       0.0500,     -1,
//   TITLE   roadfleet R1/fwd/3: road R1 fwd, chainage 300.000 to 400.000 m
//   SHORTNAMElev
//   LONGNAMEElevation
//   UNITSNAMmm
//   XUNITS  m
//   GENNAME Distance
//   XSTART  300.000
//   DATE    15/Dec/2026
//   END
//   1.2345
//   ...
//
//  - Line 1 identifies the format. Line 2 (the "format line"), comma-separated: the number
//    of channels (data columns; here 1, the consensus profile of one lane), the number of
//    points per channel (records), three layout flags, the sample interval of the
//    independent variable (here the profile spacing in m, XUNITS) and a last flag. The flags
//    are written as LTPP's text ERD profile files have them (-1, 1, 5 and -1: data in text,
//    one record per line); readers here check only the channels, points and interval.
//  - Keyword lines: an 8-character keyword (space padded), then the value; per-channel
//    keywords (SHORTNAM, LONGNAME, UNITSNAM) hold one 8-character field per channel.
//    XSTART (roadfleet's, readers that do not know a keyword ignore it) is the road
//    chainage of the first record in XUNITS: ERD distances start at 0. DATE (dd/Mon/yyyy,
//    UTC) is the revision's time when known.
//  - END ends the header. Then one record per line: the elevation in mm (%.4f, 0.1 um;
//    channels separated by a space), record k at XSTART + k * interval.
//
// Elevation in mm and distance in m, the SI choice that ProVAL and LTPP use; the profile is
// the consensus on road chainage (increasing for both lanes), any datum (docs/formats.md).
#include <cstdint>
#include <iosfwd>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "roadfleet/export/profile_run.h"

namespace roadfleet {

/// Bad ERD text: what() names the source, the line and what was expected.
class ErdError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Writes the run as an ERD file (header comment). `title` goes on the TITLE line (line
/// breaks replaced by spaces); `updated_unix_ns`, if given, on DATE. Throws
/// std::invalid_argument if the run has fewer than 2 samples or a non-positive spacing.
void write_erd(const ProfileRun& run, std::ostream& out, std::string_view title,
               std::optional<std::int64_t> updated_unix_ns = std::nullopt);
std::string erd_text(const ProfileRun& run, std::string_view title,
                     std::optional<std::int64_t> updated_unix_ns = std::nullopt);

/// The TITLE of a section's file: "roadfleet <section_id>: road <road> <dir>, chainage a to b m".
std::string erd_section_title(const ProfileRun& run, std::string_view section_id);
/// The TITLE of a road run's file: "roadfleet road <road> <dir>: sections <first> .. <last>, ...".
std::string erd_road_title(const ProfileRun& run);

/// An ERD file as read back (any number of channels).
struct ErdFile {
  std::size_t n_channels = 0;
  std::size_t n_points = 0;
  double interval = 0.0;  ///< sample interval, XUNITS
  /// Every keyword line: keyword (trailing spaces removed) -> the rest of the line as written.
  std::map<std::string, std::string> keywords;
  std::vector<std::string> units;  ///< UNITSNAM fields, one per channel (empty if absent)
  /// values[channel][point], in the channel's units.
  std::vector<std::vector<double>> values;

  /// XSTART as a number (0 if absent).
  double start() const;
};

/// Reads an ERD text file. Throws ErdError (`<source>: line <n>: <what>`) on a missing
/// ERDFILEV2.00 line, a format line without the 7 fields or with non-positive channels /
/// points / interval, a missing END, a record without one finite number per channel, or a
/// record count other than the format line's.
ErdFile read_erd(std::istream& in, const std::string& source = "ERD");

}  // namespace roadfleet
