#pragma once
// fleet-web's HTTP side (cpp-httplib): read-only GET endpoints over a FleetView and the
// static pages. Endpoints (README "Web page"):
//   /                          map (static_dir/index.html); /section.html?id=..., /fleet.html
//   /leaflet/...               Leaflet from leaflet_dir (Debian libjs-leaflet)
//   /api/config                IRI bands, base tiles (off when tiles_url is empty), poll period
//   /api/version               {"version": n, "health_version": m}: grow with every section or
//                              calibration / health sample (pages poll them)
//   /api/roads.geojson         the road network
//   /api/sections              JSON; ?road=&direction=&iri_min=&iri_max= filter every list
//   /api/sections.geojson      libs/export GeoJSON + iri_band
//   /api/sections.csv          libs/export sections.csv
//   /api/section?id=R1/fwd/3   one section with its samples
//   /api/section/profile.csv?id=, /api/section/plot.svg?id=   libs/export profile file and plot
//   /api/section/history?id=   IRI over revisions (profile store's history query, else seen here)
//   /api/section/downloads?id= the profile downloads of the section and its lane (links)
//   /api/section/profile.erd?id=, /api/section/iri.csv?id=&interval=10m|100m|0.1mi,
//   /api/section/points.csv?id=                  a section's ERD, IRI intervals, GIS points
//   /api/road/profile.erd?road=&direction=[&part=k], /api/road/points.csv?road=&direction=
//                              a lane's sections joined (as fleetctl export's erd/roads, points/)
//   /api/road/iri.csv?interval=[&road=][&direction=]   IRI intervals (iri/iri_<interval>.csv)
//   (web_exports.h: the libs/export writers of fleetctl export)
//   /api/vehicles, /api/vehicles.csv   calibrations
//   /api/services              last fleet/health of every service
// A bad parameter is 400 naming it and what was expected; an unknown section 404.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "roadfleet/fleet_web/fleet_view.h"
#include "roadfleet/fleet_web/web_json.h"

namespace roadfleet::fleet_web {

struct WebOptions {
  std::filesystem::path static_dir;   ///< the pages (services/fleet-web/web)
  std::filesystem::path leaflet_dir;  ///< /usr/share/javascript/leaflet
  std::string tiles_url;              ///< e.g. https://tile.openstreetmap.org/{z}/{x}/{y}.png; empty: no base map
  std::string tiles_attribution;
  IriBands bands = IriBands::defaults();
  std::string service_id = "fleet-web";
  std::chrono::milliseconds poll_period{2000};
};

/// Every revision of a section from the profile store, oldest first; empty if the store
/// does not know it. Throws std::exception when the store cannot be asked (timeout).
using HistoryQuery = std::function<std::vector<SectionProfileRecord>(const std::string& section_id)>;

class WebServer {
 public:
  /// `history` may be empty: the history is then what fleet-web saw itself.
  WebServer(const FleetView& view, WebOptions options, HistoryQuery history = {});
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  /// Binds address:port (port 0: any free port); returns the port. Throws
  /// std::runtime_error naming address and port when it cannot.
  int bind(const std::string& address, int port);
  /// Serves on its own thread until stop().
  void start();
  void stop();
  std::uint64_t requests() const;
  std::uint64_t history_queries_failed() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace roadfleet::fleet_web
