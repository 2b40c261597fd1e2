#include "roadfleet/fleet_web/web_server.h"

#include <httplib.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "roadfleet/geo/road_network.h"
#include "roadfleet/export/export_files.h"
#include "roadfleet/fleet_web/web_exports.h"
#include "roadfleet/store/unix_time.h"

namespace roadfleet::fleet_web {
using nlohmann::json;

namespace {

constexpr const char* kJson = "application/json";
constexpr const char* kGeoJson = "application/geo+json";
constexpr const char* kCsv = "text/csv; charset=utf-8";

/// A request the handler refuses: HTTP status and the message (names the parameter).
struct HttpError {
  int status;
  std::string message;
};

std::string required_param(const httplib::Request& req, const char* name) {
  if (!req.has_param(name) || req.get_param_value(name).empty())
    throw HttpError{400, std::string("parameter '") + name + "' missing (expected e.g. " + name + "=R1/fwd/0)"};
  return req.get_param_value(name);
}

std::optional<double> number_param(const httplib::Request& req, const char* name) {
  if (!req.has_param(name) || req.get_param_value(name).empty()) return std::nullopt;
  const std::string v = req.get_param_value(name);
  std::size_t used = 0;
  double x = NAN;
  try {
    x = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || !std::isfinite(x))
    throw HttpError{400, std::string("parameter '") + name + "': expected a number in m/km, got '" + v + "'"};
  return x;
}

std::optional<int> int_param(const httplib::Request& req, const char* name) {
  if (!req.has_param(name) || req.get_param_value(name).empty()) return std::nullopt;
  const std::string v = req.get_param_value(name);
  std::size_t used = 0;
  int x = 0;
  try {
    x = std::stoi(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size())
    throw HttpError{400, std::string("parameter '") + name + "': expected an integer, got '" + v.substr(0, 64) + "'"};
  return x;
}

std::string text_param(const httplib::Request& req, const char* name) {
  return req.has_param(name) ? req.get_param_value(name) : std::string();
}

/// A profile download (web_exports.h) as an attachment.
void send_download(httplib::Response& res, const Download& d) {
  res.set_header("Content-Disposition", "attachment; filename=\"" + d.file_name + "\"");
  res.set_content(d.body, d.content_type);
}

SectionFilter filter_of(const httplib::Request& req) {
  SectionFilter f;
  if (req.has_param("road")) f.road_id = req.get_param_value("road");
  if (req.has_param("direction")) f.direction = req.get_param_value("direction");
  if (!f.direction.empty() && f.direction != "fwd" && f.direction != "rev")
    throw HttpError{400, "parameter 'direction': expected fwd or rev, got '" + f.direction + "'"};
  f.iri_min_m_per_km = number_param(req, "iri_min");
  f.iri_max_m_per_km = number_param(req, "iri_max");
  return f;
}

}  // namespace

struct WebServer::Impl {
  const FleetView& view;
  WebOptions options;
  HistoryQuery history;
  httplib::Server server;
  std::thread thread;
  std::atomic<std::uint64_t> requests{0}, history_failed{0};
  std::mutex history_mu;
  /// section_id -> (latest revision when asked, the store's revisions): asked again only
  /// when a newer revision arrived.
  std::map<std::string, std::pair<std::uint32_t, std::vector<SectionRevision>>> history_cache;

  Impl(const FleetView& v, WebOptions o, HistoryQuery h) : view(v), options(std::move(o)), history(std::move(h)) {}

  std::vector<SectionProfileRecord> filtered(const httplib::Request& req) const {
    const SectionFilter f = filter_of(req);
    std::vector<SectionProfileRecord> v;
    for (auto& r : view.sections())
      if (f.accepts(r)) v.push_back(std::move(r));
    return v;
  }

  SectionProfileRecord section_of(const httplib::Request& req) const {
    const std::string id = required_param(req, "id");
    auto r = view.section(id);
    if (!r) throw HttpError{404, "section '" + id + "' not known (no profile received)"};
    return *r;
  }

  /// Handler wrapper: counts, no caching of API answers (pages poll), errors as text.
  void get(const std::string& pattern, std::function<void(const httplib::Request&, httplib::Response&)> fn) {
    server.Get(pattern, [this, fn = std::move(fn)](const httplib::Request& req, httplib::Response& res) {
      ++requests;
      res.set_header("Cache-Control", "no-store");
      try {
        fn(req, res);
      } catch (const HttpError& e) {
        res.status = e.status;
        res.set_content(json{{"error", e.message}}.dump(), kJson);
      } catch (const DownloadError& e) {
        res.status = e.status();
        res.set_content(json{{"error", e.what()}}.dump(), kJson);
      } catch (const std::exception& e) {
        spdlog::warn("fleet-web: {}: {}", req.path, e.what());
        res.status = 500;
        res.set_content(json{{"error", e.what()}}.dump(), kJson);
      }
    });
  }

  json history_json(const std::string& id) {
    const auto latest = view.section(id);
    std::vector<SectionRevision> seen = view.revisions_seen(id);
    if (!latest && seen.empty()) throw HttpError{404, "section '" + id + "' not known (no profile received)"};
    std::string source = "fleet-web", note;
    std::map<std::uint32_t, SectionRevision> merged;
    if (history) {
      const std::uint32_t rev = latest ? latest->revision : 0;
      std::vector<SectionRevision> stored;
      bool have = false;
      {
        std::lock_guard lk(history_mu);
        auto it = history_cache.find(id);
        if (it != history_cache.end() && it->second.first == rev) stored = it->second.second, have = true;
      }
      if (!have) {
        try {
          for (const auto& r : history(id)) stored.push_back(revision_of(r));
          std::lock_guard lk(history_mu);
          history_cache[id] = {rev, stored};
          have = true;
        } catch (const std::exception& e) {
          ++history_failed;
          note = std::string("profile store not asked: ") + e.what();
        }
      }
      if (have) source = "profile-store";
      for (const auto& s : stored) merged[s.revision] = s;
    }
    // Revisions received here and not (yet) in the store's answer.
    for (const auto& s : seen) merged.emplace(s.revision, s);
    json revs = json::array();
    for (const auto& [k, s] : merged) revs.push_back(revision_json(s));
    return {{"section_id", id}, {"source", source}, {"note", note}, {"revisions", revs}};
  }

  void routes() {
    if (!server.set_mount_point("/", options.static_dir.string()))
      throw std::runtime_error("static_dir '" + options.static_dir.string() + "': not a directory");
    if (!server.set_mount_point("/leaflet", options.leaflet_dir.string()))
      throw std::runtime_error("leaflet_dir '" + options.leaflet_dir.string() +
                               "': not a directory (Debian package libjs-leaflet)");
    get("/api/config", [this](const httplib::Request&, httplib::Response& res) {
      json roads = json::array();
      if (view.network())
        for (const auto& r : view.network()->roads()) roads.push_back({{"road_id", r.road_id}, {"name", r.name}});
      res.set_content(json{{"service_id", options.service_id},
                           {"tiles_url", options.tiles_url},
                           {"tiles_attribution", options.tiles_attribution},
                           {"iri_bands", bands_json(options.bands)},
                           {"poll_period_ms", options.poll_period.count()},
                           {"roads", roads}}
                          .dump(),
                      kJson);
    });
    get("/api/version", [this](const httplib::Request&, httplib::Response& res) {
      res.set_content(json{{"version", view.version()}, {"health_version", view.health_version()}}.dump(), kJson);
    });
    get("/api/roads.geojson", [this](const httplib::Request&, httplib::Response& res) {
      const json fc = view.network() ? road_network_to_geojson(*view.network())
                                     : json{{"type", "FeatureCollection"}, {"features", json::array()}};
      res.set_content(fc.dump(), kGeoJson);
    });
    get("/api/sections", [this](const httplib::Request& req, httplib::Response& res) {
      res.set_content(sections_json(filtered(req), options.bands).dump(), kJson);
    });
    get("/api/sections.geojson", [this](const httplib::Request& req, httplib::Response& res) {
      const auto v = filtered(req);
      json fc = view.network() ? sections_geojson(*view.network(), v, options.bands)
                               : json{{"type", "FeatureCollection"}, {"features", json::array()}};
      if (!view.network()) {
        json ids = json::array();
        for (const auto& r : v) ids.push_back(r.section_id);
        fc["not_in_network"] = ids;
      }
      res.set_content(fc.dump(), kGeoJson);
    });
    get("/api/sections.csv", [this](const httplib::Request& req, httplib::Response& res) {
      res.set_header("Content-Disposition", "attachment; filename=\"sections.csv\"");
      res.set_content(sections_csv(filtered(req)), kCsv);
    });
    get("/api/section", [this](const httplib::Request& req, httplib::Response& res) {
      res.set_content(section_json(section_of(req), options.bands, true).dump(), kJson);
    });
    get("/api/section/profile.csv", [this](const httplib::Request& req, httplib::Response& res) {
      const auto r = section_of(req);
      if (r.elevations_m.empty()) throw HttpError{404, "section '" + r.section_id + "' has no profile samples"};
      res.set_header("Content-Disposition",
                     "attachment; filename=\"" + section_file_stem(r.section_id) + ".csv\"");
      res.set_content(profile_csv(r), kCsv);
    });
    get("/api/section/plot.svg", [this](const httplib::Request& req, httplib::Response& res) {
      const auto r = section_of(req);
      if (r.elevations_m.empty()) throw HttpError{404, "section '" + r.section_id + "' has no profile samples"};
      res.set_content(section_plot_svg(r), "image/svg+xml");
    });
    // Profile exports (web_exports.h): per section, per lane, per road or the network.
    const RoadNetwork* net = view.network() ? &*view.network() : nullptr;
    get("/api/section/downloads", [this, net](const httplib::Request& req, httplib::Response& res) {
      res.set_content(section_downloads_json(view.sections(), section_of(req), net).dump(), kJson);
    });
    get("/api/section/profile.erd", [this](const httplib::Request& req, httplib::Response& res) {
      send_download(res, section_erd(section_of(req)));
    });
    get("/api/section/iri.csv", [this](const httplib::Request& req, httplib::Response& res) {
      send_download(res, section_iri_csv(section_of(req), text_param(req, "interval")));
    });
    get("/api/section/points.csv", [this, net](const httplib::Request& req, httplib::Response& res) {
      send_download(res, section_points_csv(net, section_of(req)));
    });
    get("/api/road/profile.erd", [this](const httplib::Request& req, httplib::Response& res) {
      send_download(res, road_erd(view.sections(), text_param(req, "road"), text_param(req, "direction"), int_param(req, "part")));
    });
    get("/api/road/iri.csv", [this](const httplib::Request& req, httplib::Response& res) {
      send_download(res, road_iri_csv(view.sections(), text_param(req, "road"), text_param(req, "direction"),
                             text_param(req, "interval")));
    });
    get("/api/road/points.csv", [this, net](const httplib::Request& req, httplib::Response& res) {
      send_download(res, road_points_csv(net, view.sections(), text_param(req, "road"), text_param(req, "direction")));
    });
    get("/api/section/history", [this](const httplib::Request& req, httplib::Response& res) {
      res.set_content(history_json(required_param(req, "id")).dump(), kJson);
    });
    get("/api/vehicles", [this](const httplib::Request&, httplib::Response& res) {
      res.set_content(vehicles_json(view.vehicles()).dump(), kJson);
    });
    get("/api/vehicles.csv", [this](const httplib::Request&, httplib::Response& res) {
      res.set_header("Content-Disposition", "attachment; filename=\"vehicles.csv\"");
      res.set_content(vehicles_csv(view.vehicles()), kCsv);
    });
    get("/api/services", [this](const httplib::Request&, httplib::Response& res) {
      res.set_content(services_json(view.services(), unix_now_ns()).dump(), kJson);
    });
    server.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
      if (res.body.empty()) res.set_content("not found: " + req.path + "\n", "text/plain");
    });
  }
};

WebServer::WebServer(const FleetView& view, WebOptions options, HistoryQuery history)
    : impl_(std::make_unique<Impl>(view, std::move(options), std::move(history))) {
  impl_->routes();
}

WebServer::~WebServer() { stop(); }

int WebServer::bind(const std::string& address, int port) {
  const int got = port == 0 ? impl_->server.bind_to_any_port(address) : (impl_->server.bind_to_port(address, port) ? port : -1);
  if (got <= 0)
    throw std::runtime_error("cannot listen on " + address + ":" + std::to_string(port) +
                             " (address not local, or the port is in use)");
  return got;
}

void WebServer::start() {
  impl_->thread = std::thread([this] { impl_->server.listen_after_bind(); });
}

void WebServer::stop() {
  impl_->server.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

std::uint64_t WebServer::requests() const { return impl_->requests; }
std::uint64_t WebServer::history_queries_failed() const { return impl_->history_failed; }

}  // namespace roadfleet::fleet_web
