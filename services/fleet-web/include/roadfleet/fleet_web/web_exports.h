#pragma once
// fleet-web's profile downloads (README "Web page", docs/formats.md "Profile exports"): the
// ERD files, IRI at the report intervals and GIS point files of `fleetctl export`, made
// from the sections fleet-web holds with the same libs/export writers
// (profile_export_files.h; records through export/from_store.h as `fleetctl export` does),
// so a lane's ERD or points file is the bytes `fleetctl export` writes for the same
// revisions, under the same name. No HTTP here (web_server.h routes to these).
//
// Per section (its profile alone, as erd/sections/ holds it):
//   ERD; IRI per report interval (the section's own run: the Golden Car starts afresh at
//   the section's first sample); points with lat/lon (needs the road in the network).
// Per road lane (road + direction: the lane's sections joined, profile_run.h):
//   ERD (one file per run; `part` 1..n picks one when gaps split the lane); points.
// Per road or the whole network (direction and road optional): IRI per report interval,
//   iri/iri_<name>.csv of `fleetctl export` when neither is given.
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "roadfleet/geo/road_network.h"
#include "roadfleet/store/profile_store.h"

namespace roadfleet::fleet_web {

/// A file to download: its name (Content-Disposition), MIME type and content.
struct Download {
  std::string file_name;
  std::string content_type;
  std::string body;
};

/// A download that cannot be made: HTTP status (400: bad parameter, 404: nothing to export)
/// and what() naming the parameter or the section / lane.
class DownloadError : public std::runtime_error {
 public:
  DownloadError(int status, const std::string& what) : std::runtime_error(what), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

/// `<stem>.erd` (erd/sections/). 404 if the section has fewer than 2 profile samples.
Download section_erd(const SectionProfileRecord& section);
/// `<stem>_iri_<interval>.csv`; interval "10m", "100m" or "0.1mi" (else 400 naming it).
Download section_iri_csv(const SectionProfileRecord& section, std::string_view interval);
/// `<stem>_points.csv`. 404 if there is no network or its road is not in it.
Download section_points_csv(const RoadNetwork* net, const SectionProfileRecord& section);

/// A lane's ERD file, named as erd/roads/ names it. `sections`: every section held (the
/// lane's are picked). 404 if the lane has no profile; with several runs `part` (1-based)
/// is required, 400 when missing or out of range (the message gives the count).
Download road_erd(std::span<const SectionProfileRecord> sections, const std::string& road_id,
                  const std::string& direction, std::optional<int> part);
/// IRI per report interval of the sections of `road_id` (empty: every road) and
/// `direction` (empty: both), joined per lane: `iri_<interval>.csv` for all,
/// `<road>[_<dir>]_iri_<interval>.csv` otherwise.
Download road_iri_csv(std::span<const SectionProfileRecord> sections, const std::string& road_id,
                      const std::string& direction, std::string_view interval);
/// A lane's points file (points/<lane>.csv). 404 without a network, the road in it, or a profile.
Download road_points_csv(const RoadNetwork* net, std::span<const SectionProfileRecord> sections,
                         const std::string& road_id, const std::string& direction);

/// The downloads the section page links: {"section": [...], "lane": [...]}, each entry
/// {"kind", "label", "href", "file_name"}; hrefs relative to the page (api/...). The lane's
/// ERD is the run holding the section (its part when the lane has several).
nlohmann::json section_downloads_json(std::span<const SectionProfileRecord> sections,
                                      const SectionProfileRecord& section, const RoadNetwork* net);

}  // namespace roadfleet::fleet_web
