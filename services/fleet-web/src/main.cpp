// fleet-web: a read-only web page of the fleet's results. Subscribes (as a late joiner)
// to fleet/section_profiles, fleet/vehicle_calibrations and fleet/health, asks the
// profile store for section histories, and serves the map, section and fleet pages and
// their JSON/GeoJSON/CSV over HTTP (cpp-httplib). Thin: the work is in fleet_view.h,
// web_json.h and web_server.h.
//
//   fleet-web --config config/services/fleet-web.yaml [--roads FILE] [--port N] [--dds FILE]
//
// Config (service YAML, see services/common service_main.h; paths relative to the file):
//   fleet_web:
//     service_id: fleet-web-1
//     bind_address: 127.0.0.1        # local only by default
//     port: 8642                     # 0: any free port (the URL is logged)
//     roads: ""                      # road network GeoJSON the sections are drawn on
//     static_dir: ../../services/fleet-web/web
//     leaflet_dir: /usr/share/javascript/leaflet
//     tiles_url: ""                  # base map tiles; empty: none (works offline)
//     tiles_attribution: ""
//     iri_band_limits_m_per_km: [1.5, 2.7, 4.0, 6.0]
//     iri_band_colours: [...], iri_band_labels: [...]
//     history_timeout_s: 3           # profile-store history query
//     poll_period_s: 2               # how often pages look for updates
// Exit codes (service_main.h): 0 clean shutdown, 1 runtime failure (also a port that
// cannot be bound), 2 bad command line, 3 bad configuration.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "roadfleet/fleet_web/fleet_view.h"
#include "roadfleet/fleet_web/store_query_client.h"
#include "roadfleet/fleet_web/web_server.h"
#include "roadfleet/services/service_main.h"
#include "roadfleet/store/unix_time.h"
#include "roadfleet/transport/endpoint.h"

namespace fs = std::filesystem;
using namespace roadfleet;
using namespace roadfleet::services;
using namespace std::chrono_literals;

namespace {
std::vector<std::string> string_list(const ServiceContext& ctx, const std::string& key,
                                     const std::vector<std::string>& fallback) {
  const YAML::Node n = ctx.section[key];
  if (!n || n.IsNull()) return fallback;
  if (!n.IsSequence())
    throw ServiceConfigError(ctx.config_path.string() + ":" + std::to_string(n.Mark().line + 1) + ": fleet_web." +
                             key + ": must be a list of strings");
  return n.as<std::vector<std::string>>();
}
std::vector<double> number_list(const ServiceContext& ctx, const std::string& key, const std::vector<double>& fallback) {
  const YAML::Node n = ctx.section[key];
  if (!n || n.IsNull()) return fallback;
  try {
    if (!n.IsSequence()) throw YAML::Exception(n.Mark(), "not a list");
    return n.as<std::vector<double>>();
  } catch (const YAML::Exception&) {
    throw ServiceConfigError(ctx.config_path.string() + ":" + std::to_string(n.Mark().line + 1) + ": fleet_web." +
                             key + ": must be a list of numbers (m/km)");
  }
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fleet-web - read-only web page of the roadfleet sections, vehicles and services"};
  fs::path config_file, dds_file, roads_file;
  std::string log_level, bind_address;
  int port = -1;
  app.add_option("--config", config_file, "service YAML (config/services/fleet-web.yaml)")->required();
  app.add_option("--dds", dds_file, "DDS config YAML (overrides the service YAML's dds_config)");
  app.add_option("--roads", roads_file, "road network GeoJSON (overrides fleet_web.roads)");
  app.add_option("--port", port, "HTTP port (overrides fleet_web.port; 0: any free port)")->check(CLI::Range(0, 65535));
  app.add_option("--bind", bind_address, "address to listen on (overrides fleet_web.bind_address)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error (overrides log_level)");

  std::optional<RoadNetwork> network;
  fleet_web::WebOptions options;
  std::chrono::milliseconds history_timeout{3000};
  auto configure = [&] {
    ServiceContext ctx = load_service_context(config_file, "fleet_web");
    ctx.check_keys({"service_id", "bind_address", "port", "roads", "static_dir", "leaflet_dir", "tiles_url",
                    "tiles_attribution", "iri_band_limits_m_per_km", "iri_band_colours", "iri_band_labels",
                    "history_timeout_s", "poll_period_s"});
    if (!log_level.empty()) set_log_level(log_level);
    if (!dds_file.empty()) {
      ctx.dds = transport::DdsConfig::load(dds_file);
      ctx.dds.apply_env_overrides();
    }
    const auto where = [&](const std::string& key) { return ctx.config_path.string() + ": fleet_web." + key + ": "; };
    options.service_id = ctx.get_string("service_id", ctx.dds.service_id("fleet_web", "fleet-web"));
    if (bind_address.empty()) bind_address = ctx.get_string("bind_address", "127.0.0.1");
    if (port < 0) port = static_cast<int>(ctx.get_int("port", 8642));
    if (port < 0 || port > 65535) throw ServiceConfigError(where("port") + "expected 0..65535, got " + std::to_string(port));
    options.static_dir = ctx.get_path("static_dir");
    if (options.static_dir.empty() || !fs::is_regular_file(options.static_dir / "index.html"))
      throw ServiceConfigError(where("static_dir") + "'" + options.static_dir.string() +
                               "' must be the directory of the pages (index.html)");
    options.leaflet_dir = ctx.get_path("leaflet_dir", "/usr/share/javascript/leaflet");
    if (!fs::is_regular_file(options.leaflet_dir / "leaflet.js"))
      throw ServiceConfigError(where("leaflet_dir") + "'" + options.leaflet_dir.string() +
                               "' has no leaflet.js (Debian package libjs-leaflet)");
    options.tiles_url = ctx.get_string("tiles_url", "");
    options.tiles_attribution = ctx.get_string("tiles_attribution", "");
    const auto d = fleet_web::IriBands::defaults();
    options.bands = {number_list(ctx, "iri_band_limits_m_per_km", d.limits_m_per_km),
                     string_list(ctx, "iri_band_colours", d.colours), string_list(ctx, "iri_band_labels", d.labels)};
    if (const auto why = options.bands.check(); !why.empty()) throw ServiceConfigError(where("iri_band_*") + why);
    const double ht = ctx.get_double("history_timeout_s", 3.0), pp = ctx.get_double("poll_period_s", 2.0);
    if (!(ht > 0)) throw ServiceConfigError(where("history_timeout_s") + "must be > 0");
    if (!(pp > 0)) throw ServiceConfigError(where("poll_period_s") + "must be > 0");
    history_timeout = std::chrono::milliseconds(static_cast<long long>(ht * 1000));
    options.poll_period = std::chrono::milliseconds(static_cast<long long>(pp * 1000));
    if (roads_file.empty()) roads_file = ctx.get_path("roads");
    if (!roads_file.empty()) {
      try {
        network = load_road_network(roads_file);
      } catch (const std::exception& e) {
        throw ServiceConfigError(where("roads") + e.what());
      }
    }
    return ServiceIdentity{options.service_id, "fleet-web", ctx.dds, ctx.health_period};
  };

  auto run = [&](ServiceRuntime& rt) {
    const std::string service_id = rt.identity().service_id;
    const bool has_network = network.has_value();
    fleet_web::FleetView view(std::move(network));
    const auto& participant = rt.participant();
    fleet_web::StoreQueryClient store(participant, service_id + "-" + std::to_string(::getpid()), history_timeout);
    fleet_web::WebServer web(view, options, [&](const std::string& id) { return store.history(id); });
    const int bound = web.bind(bind_address, port);

    const auto rejected = [&](const char* what, const std::string& id, const std::string& why) {
      if (!why.empty()) spdlog::warn("{}: {} '{}' ignored: {}", service_id, what, id, why);
    };
    transport::Subscriber<fleet::SectionProfile> profiles_in(
        participant, transport::topics::kSectionProfiles,
        [&](const fleet::SectionProfile& s) { rejected("section profile", s.section_id(), view.put(s)); });
    transport::Subscriber<fleet::VehicleCalibration> calibrations_in(
        participant, transport::topics::kVehicleCalibrations,
        [&](const fleet::VehicleCalibration& c) { rejected("calibration", c.vehicle_id(), view.put(c)); });
    transport::Subscriber<fleet::Health> health_in(participant, transport::topics::kHealth,
                                                   [&](const fleet::Health& h) { view.put(h, unix_now_ns()); });
    web.start();
    auto& health = rt.health();
    health.set_state("running");
    spdlog::info("{}: serving http://{}:{}/ (roads: {}; DDS domain {})", service_id, bind_address, bound,
                 has_network ? roads_file.string() : std::string("none, map without geometry"),
                 rt.identity().dds.domain_id);
    while (!rt.shutdown().wait_for(500ms)) {
      const auto c = view.counters();
      health.set("sections", static_cast<double>(view.sections().size()));
      health.set("vehicles", static_cast<double>(view.vehicles().size()));
      health.set("profiles_received", static_cast<double>(c.profiles_received));
      health.set("profiles_rejected", static_cast<double>(c.profiles_rejected));
      health.set("calibrations_received", static_cast<double>(c.calibrations_received));
      health.set("http_requests", static_cast<double>(web.requests()));
      health.set("history_queries_failed", static_cast<double>(web.history_queries_failed()));
      health.set("port", bound);
    }
    web.stop();
  };
  return run_service(app, argc, argv, configure, run);
}
