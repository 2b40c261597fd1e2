// fleetctl DDS commands: status, sections, show, vehicles, export, resolve.
// Queries go to the profile store over fleet/queries, resolve to the fleet-solver over
// fleet/admin_queries (its own topic: with DDS Security only role fleetctl-admin may write
// it), replies come on fleet/query_replies (correlation id in the payload; kinds, arguments and statuses of
// services/common query_protocol.h); status listens to fleet/health. Human tables by default, --json for
// scripts. Timeouts and "not found" exit with kFailed and a message.
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <optional>
#include <thread>

#include "commands.h"
#include "roadfleet.h"
#include "roadfleet/export/export_files.h"
#include "roadfleet/export/from_store.h"
#include "roadfleet/geo/road_network.h"
#include "roadfleet/services/query_protocol.h"
#include "roadfleet/services/section_result_convert.h"
#include "roadfleet/services/store_records.h"
#include "roadfleet/store/unix_time.h"
#include "roadfleet/transport/config.h"
#include "roadfleet/transport/endpoint.h"
#include "roadfleet/transport/names.h"
#include "roadfleet/transport/participant.h"

namespace fleetctl {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using roadfleet::services::QueryStatus;
namespace kind = roadfleet::services::query_kind;
namespace arg = roadfleet::services::query_arg;

struct DdsOptions {
  std::string dds_file;
  std::string role;  ///< DDS Security role; empty: env ROADFLEET_DDS_SECURITY_ROLE, else "fleetctl"
  double timeout_s = 5.0;
  bool json = false;
};

/// config/dds/dds.yaml next to the executable (walking up from its directory: installed
/// trees and build trees), else the source tree's (transport's default_qos_file folder).
fs::path default_dds_config() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec)
    for (fs::path d = exe.parent_path(); !d.empty(); d = d.parent_path()) {
      for (const auto& rel : {fs::path("config/dds/dds.yaml"), fs::path("share/roadfleet/config/dds/dds.yaml")})
        if (fs::is_regular_file(d / rel)) return d / rel;
      if (d == d.root_path()) break;
    }
  return roadfleet::transport::default_qos_file().parent_path() / "dds.yaml";
}

roadfleet::transport::DdsConfig load_dds(const DdsOptions& o) {
  const fs::path file = o.dds_file.empty() ? default_dds_config() : fs::path(o.dds_file);
  try {
    auto cfg = roadfleet::transport::DdsConfig::load(file);
    cfg.apply_env_overrides();
    if (!o.role.empty()) cfg.security.role = o.role;
    cfg.security.set_default_role("fleetctl");  // read-only unless told otherwise
    return cfg;
  } catch (const roadfleet::transport::ConfigError& e) {
    throw InputError(e.what());
  }
}

std::chrono::milliseconds timeout_of(const DdsOptions& o) {
  return std::chrono::milliseconds(static_cast<long long>(o.timeout_s * 1000.0));
}

void add_dds_options(CLI::App* cmd, DdsOptions& o, double default_timeout_s) {
  o.timeout_s = default_timeout_s;
  cmd->add_option("--dds", o.dds_file, "DDS config YAML (default: config/dds/dds.yaml of this installation)");
  cmd->add_option("--timeout", o.timeout_s, "seconds to wait for services")->capture_default_str()->check(
      CLI::PositiveNumber);
  cmd->add_flag("--json", o.json, "JSON output for scripts");
  cmd->add_option("--role", o.role,
                  "DDS Security role when security is on (default fleetctl, read-only; fleetctl-admin for resolve; "
                  "env ROADFLEET_DDS_SECURITY_ROLE)");
}

// ---------------------------------------------------------------- query client

class QueryClient {
 public:
  /// `query_topic`: fleet/queries (the profile store) or fleet/admin_queries (the fleet-solver).
  explicit QueryClient(const roadfleet::transport::DdsConfig& cfg,
                       const roadfleet::transport::TopicSpec& query_topic = roadfleet::transport::topics::kQueries)
      : cfg_(cfg),
        participant_(cfg),
        client_id_("fleetctl-" + std::to_string(::getpid())),
        replies_(participant_, roadfleet::transport::topics::kQueryReplies,
                 [this](const fleet::QueryReply& r) {
                   if (r.client_id() != client_id_) return;
                   std::lock_guard lk(mu_);
                   replies_by_id_.emplace(r.correlation_id(), r);
                   cv_.notify_all();
                 }),
        queries_(participant_, query_topic) {}

  /// Sends the query (again every second) until a reply arrives; throws on timeout.
  fleet::QueryReply ask(std::string_view query_kind, const std::vector<std::pair<std::string, std::string>>& args,
                        std::chrono::milliseconds timeout, const std::string& who = "profile store") {
    const auto deadline = Clock::now() + timeout;
    if (!queries_.wait_for_matched(1, timeout) ||
        !replies_.wait_for_matched(1, std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now())))
      throw std::runtime_error("no " + who + " on DDS domain " + std::to_string(cfg_.domain_id) + " within " +
                               fmt_seconds(timeout));
    const std::string correlation_id = client_id_ + "-" + std::to_string(++counter_) + "-" +
                                       std::to_string(Clock::now().time_since_epoch().count());
    const fleet::Query q = roadfleet::services::make_query(client_id_, correlation_id, query_kind, args);
    // The replier may match our reply reader a moment after we matched it (its reply is
    // then lost): resend with back-off, 150 ms doubling up to 1 s.
    std::chrono::milliseconds wait = 150ms;
    while (Clock::now() < deadline) {
      if (!queries_.write(q)) spdlog::warn("query write failed");
      std::unique_lock lk(mu_);
      const auto until = std::min(deadline, Clock::now() + wait);
      wait = std::min<std::chrono::milliseconds>(2 * wait, 1000ms);
      if (cv_.wait_until(lk, until, [&] { return replies_by_id_.count(q.correlation_id()) > 0; }))
        return replies_by_id_.at(q.correlation_id());
    }
    throw std::runtime_error("no reply from the " + who + " to '" + std::string(query_kind) + "' within " +
                             fmt_seconds(timeout));
  }

  static std::string fmt_seconds(std::chrono::milliseconds t) {
    std::ostringstream os;
    os << static_cast<double>(t.count()) / 1000.0 << " s";
    return os.str();
  }

 private:
  roadfleet::transport::DdsConfig cfg_;
  roadfleet::transport::Participant participant_;
  std::string client_id_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::map<std::string, fleet::QueryReply> replies_by_id_;
  roadfleet::transport::Subscriber<fleet::QueryReply> replies_;
  roadfleet::transport::Publisher<fleet::Query> queries_;
  int counter_ = 0;
};

/// A reply that is not ok -> exception (exit kFailed) with the status and the reply's error.
void check_reply(const fleet::QueryReply& r) {
  const QueryStatus status = roadfleet::services::status_of(r);
  if (status == QueryStatus::kOk) return;
  throw std::runtime_error(std::string(roadfleet::services::to_string(status)) + ": " + r.error());
}

// ---------------------------------------------------------------- formatting

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(); }

// "2.10 .. 2.55" or "-" when unknown.
std::string interval_text(const fleet::SectionProfile& s) {
  if (!std::isfinite(s.iri_low_m_per_km()) || !std::isfinite(s.iri_high_m_per_km())) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.3f .. %.3f", s.iri_low_m_per_km(), s.iri_high_m_per_km());
  return b;
}

json profile_json(const fleet::SectionProfile& s, bool with_samples) {
  json j{{"section_id", s.section_id()},
         {"road_id", s.road_id()},
         {"direction", s.direction()},
         {"start_m", s.start_m()},
         {"end_m", s.end_m()},
         {"spacing_m", s.spacing_m()},
         {"n_samples", s.elevations_m().size()},
         {"pass_spread_rms_m", s.pass_spread_rms_m()},
         {"iri_m_per_km", s.iri_m_per_km()},
         {"iri_low_m_per_km", finite_or_null(s.iri_low_m_per_km())},
         {"iri_high_m_per_km", finite_or_null(s.iri_high_m_per_km())},
         {"flags", roadfleet::services::split_flags(s.flags())},
         {"iso8608_class", s.iso8608_class()},
         {"n_vehicles", s.n_vehicles()},
         {"n_passes", s.n_passes()},
         {"vehicle_ids", s.vehicle_ids()},
         {"revision", s.revision()},
         {"updated_unix_ns", s.updated_unix_ns()}};
  if (with_samples) {
    j["elevations_m"] = s.elevations_m();
    j["pass_spread_m"] = s.pass_spread_m();
  }
  return j;
}

json calibration_json(const fleet::VehicleCalibration& c) {
  json params = json::object();
  for (std::size_t i = 0; i < c.parameter_names().size() && i < c.parameters().size(); ++i)
    params[c.parameter_names()[i]] = c.parameters()[i];
  return {{"vehicle_id", c.vehicle_id()}, {"model", c.model()},         {"parameters", params},
          {"n_sections", c.n_sections()}, {"objective", c.objective()}, {"revision", c.revision()},
          {"updated_unix_ns", c.updated_unix_ns()}};
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

/// Left-aligned text table.
void print_table(const std::vector<std::string>& head, const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> w(head.size());
  for (std::size_t i = 0; i < head.size(); ++i) w[i] = head[i].size();
  for (const auto& r : rows)
    for (std::size_t i = 0; i < r.size() && i < w.size(); ++i) w[i] = std::max(w[i], r[i].size());
  auto line = [&](const std::vector<std::string>& r) {
    std::string s;
    for (std::size_t i = 0; i < r.size(); ++i) {
      s += r[i];
      if (i + 1 < r.size()) s += std::string(w[i] - r[i].size() + 2, ' ');
    }
    std::cout << s << "\n";
  };
  line(head);
  for (const auto& r : rows) line(r);
}

void print_sections(const std::vector<fleet::SectionProfile>& v) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& s : v)
    rows.push_back({s.section_id(), fmt("%.1f", s.start_m()), fmt("%.1f", s.end_m()), fmt("%.3f", s.iri_m_per_km()),
                    interval_text(s), s.iso8608_class(), std::to_string(s.n_vehicles()), std::to_string(s.n_passes()),
                    std::to_string(s.revision()), s.flags().empty() ? "-" : s.flags()});
  print_table({"section_id", "start_m", "end_m", "iri_m_per_km", "iri_90%_interval", "class", "vehicles", "passes",
               "revision", "flags"},
              rows);
  std::cout << v.size() << " section(s)\n";
}

/// Unix ns -> `YYYY-MM-DDTHH:MM:SSZ`.
std::string utc_of(std::int64_t unix_ns) { return roadfleet::format_utc(unix_ns, "%Y-%m-%dT%H:%M:%SZ"); }

/// How a section's IRI moved over its stored revisions (oldest first, as the store replies):
/// revision, when it was solved, IRI with its interval (when the profile carries one), the change
/// from the previous revision, class, vehicles
/// and passes. A new campaign shows as a jump in time and, where the road changed, in IRI.
void print_history(const std::string& section_id, const std::vector<fleet::SectionProfile>& v) {
  std::vector<std::vector<std::string>> rows;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto& s = v[i];
    std::string change = "-";
    if (i > 0 && v[i - 1].iri_m_per_km() > 0)
      change = fmt("%+.1f%%", 100.0 * (s.iri_m_per_km() / v[i - 1].iri_m_per_km() - 1.0));
    rows.push_back({std::to_string(s.revision()), utc_of(s.updated_unix_ns()), fmt("%.3f", s.iri_m_per_km()),
                    interval_text(s), change, s.iso8608_class(), std::to_string(s.n_vehicles()), std::to_string(s.n_passes()),
                    fmt("%.1f", s.start_m()) + "-" + fmt("%.1f", s.end_m())});
  }
  std::cout << section_id << ": " << v.size() << " revision(s)\n";
  print_table({"revision", "updated_utc", "iri_m_per_km", "iri_90pct_m_per_km", "change", "class", "vehicles", "passes",
               "chainage_m"},
              rows);
  if (v.size() >= 2 && v.front().iri_m_per_km() > 0)
    std::cout << "IRI " << fmt("%.3f", v.front().iri_m_per_km()) << " -> " << fmt("%.3f", v.back().iri_m_per_km())
              << " m/km (" << fmt("%+.1f%%", 100.0 * (v.back().iri_m_per_km() / v.front().iri_m_per_km() - 1.0))
              << ") from revision " << v.front().revision() << " to " << v.back().revision() << "\n";
}

// "a,b,c,d" -> four numbers.
std::vector<std::string> parse_bbox(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  for (std::string p; std::getline(ss, p, ',');) parts.push_back(p);
  if (parts.size() != 4) throw CLI::ValidationError("--bbox", "expected min_lat,min_lon,max_lat,max_lon");
  for (const auto& p : parts) {
    std::size_t used = 0;
    try {
      (void)std::stod(p, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != p.size() || p.empty()) throw CLI::ValidationError("--bbox", "'" + p + "' is not a number");
  }
  return parts;
}

// ---------------------------------------------------------------- commands

void run_status(const DdsOptions& o) {
  const auto cfg = load_dds(o);
  roadfleet::transport::Participant p(cfg);
  std::mutex mu;
  std::map<std::string, fleet::Health> seen;
  roadfleet::transport::Subscriber<fleet::Health> sub(p, roadfleet::transport::topics::kHealth,
                                                      [&](const fleet::Health& h) {
                                                        std::lock_guard lk(mu);
                                                        seen[h.service_id()] = h;
                                                      });
  std::this_thread::sleep_for(timeout_of(o));
  std::lock_guard lk(mu);
  const auto now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::system_clock::now().time_since_epoch())
                          .count();
  if (seen.empty())
    throw std::runtime_error("no services seen on DDS domain " + std::to_string(cfg.domain_id) + " within " +
                             QueryClient::fmt_seconds(timeout_of(o)));
  if (o.json) {
    json arr = json::array();
    for (const auto& [id, h] : seen) {
      json counters = json::object();
      for (const auto& c : h.counters()) counters[c.name()] = c.value();
      arr.push_back({{"service_id", id},
                     {"service_kind", h.service_kind()},
                     {"state", h.state()},
                     {"pid", h.pid()},
                     {"age_s", static_cast<double>(now_ns - h.unix_ns()) * 1e-9},
                     {"counters", counters}});
    }
    std::cout << arr.dump(2) << "\n";
    return;
  }
  std::vector<std::vector<std::string>> rows;
  for (const auto& [id, h] : seen) {
    std::string counters;
    for (const auto& c : h.counters()) {
      if (!counters.empty()) counters += ' ';
      counters += c.name() + "=" + fmt("%g", c.value());
    }
    rows.push_back({id, h.service_kind(), h.state(), std::to_string(h.pid()),
                    fmt("%.1f", static_cast<double>(now_ns - h.unix_ns()) * 1e-9), counters});
  }
  print_table({"service_id", "kind", "state", "pid", "age_s", "counters"}, rows);
}

struct SectionsOptions {
  DdsOptions dds;
  std::string road, bbox;
  double iri_above = NAN;
};

void run_sections(const SectionsOptions& o) {
  std::vector<std::pair<std::string, std::string>> args;
  std::string_view k = kind::kSections;
  if (!o.bbox.empty()) {
    const auto b = parse_bbox(o.bbox);
    k = kind::kBbox;
    args = {{std::string(arg::kMinLat), b[0]},
            {std::string(arg::kMinLon), b[1]},
            {std::string(arg::kMaxLat), b[2]},
            {std::string(arg::kMaxLon), b[3]}};
  } else if (!o.road.empty()) {
    k = kind::kRoad;
    args = {{std::string(arg::kRoadId), o.road}};
  } else if (!std::isnan(o.iri_above)) {
    k = kind::kIriAbove;
    args = {{std::string(arg::kIriMPerKm), fmt("%.17g", o.iri_above)}};
  }
  QueryClient client(load_dds(o.dds));
  const auto reply = client.ask(k, args, timeout_of(o.dds));
  check_reply(reply);
  // Filters the store did not apply (one server-side filter per query).
  std::vector<fleet::SectionProfile> v;
  for (const auto& s : reply.profiles()) {
    if (!o.road.empty() && s.road_id() != o.road) continue;
    if (!std::isnan(o.iri_above) && !(s.iri_m_per_km() > o.iri_above)) continue;
    v.push_back(s);
  }
  if (o.dds.json) {
    json arr = json::array();
    for (const auto& s : v) arr.push_back(profile_json(s, false));
    std::cout << arr.dump(2) << "\n";
  } else {
    print_sections(v);
  }
}

struct ShowOptions {
  DdsOptions dds;
  std::string section_id;
  bool history = false;
};

void run_show(const ShowOptions& o) {
  QueryClient client(load_dds(o.dds));
  const auto reply = client.ask(o.history ? kind::kHistory : kind::kSection, {{std::string(arg::kSectionId), o.section_id}},
                                timeout_of(o.dds));
  check_reply(reply);
  if (o.dds.json) {
    if (o.history) {
      json arr = json::array();
      for (const auto& s : reply.profiles()) arr.push_back(profile_json(s, true));
      std::cout << arr.dump(2) << "\n";
    } else {
      std::cout << profile_json(reply.profiles().at(0), true).dump(2) << "\n";
    }
    return;
  }
  if (o.history) {
    print_history(o.section_id, reply.profiles());
    return;
  }
  const auto& s = reply.profiles().at(0);
  const auto& z = s.elevations_m();
  const auto [lo, hi] = z.empty() ? std::pair{0.0, 0.0} : std::pair{*std::min_element(z.begin(), z.end()),
                                                                      *std::max_element(z.begin(), z.end())};
  std::string vehicles;
  for (const auto& v : s.vehicle_ids()) vehicles += (vehicles.empty() ? "" : ", ") + v;
  std::cout << "section        " << s.section_id() << "\n"
            << "road           " << s.road_id() << " (" << s.direction() << ")\n"
            << "chainage       " << fmt("%.2f", s.start_m()) << " .. " << fmt("%.2f", s.end_m()) << " m\n"
            << "IRI            " << fmt("%.3f", s.iri_m_per_km()) << " m/km, ISO 8608 class " << s.iso8608_class()
            << "\n"
            << "IRI interval   " << interval_text(s) << " m/km (90 %)\n"
            << "profile        " << z.size() << " samples every " << fmt("%.3f", s.spacing_m()) << " m, "
            << fmt("%.2f", lo * 1e3) << " .. " << fmt("%.2f", hi * 1e3) << " mm\n"
            << "pass spread    " << fmt("%.2f", s.pass_spread_rms_m() * 1e3) << " mm RMS about the consensus\n"
            << "flags          " << (s.flags().empty() ? "-" : s.flags()) << "\n"
            << "vehicles       " << s.n_vehicles() << " (" << vehicles << "), " << s.n_passes() << " passes\n"
            << "revision       " << s.revision() << "\n";
}

void run_vehicles(const DdsOptions& o) {
  QueryClient client(load_dds(o));
  const auto reply = client.ask(kind::kVehicles, {}, timeout_of(o));
  check_reply(reply);
  if (o.json) {
    json arr = json::array();
    for (const auto& c : reply.calibrations()) arr.push_back(calibration_json(c));
    std::cout << arr.dump(2) << "\n";
    return;
  }
  std::vector<std::vector<std::string>> rows;
  for (const auto& c : reply.calibrations()) {
    std::string params;
    for (std::size_t i = 0; i < c.parameter_names().size() && i < c.parameters().size(); ++i)
      params += (params.empty() ? "" : " ") + c.parameter_names()[i] + "=" + fmt("%.4g", c.parameters()[i]);
    rows.push_back({c.vehicle_id(), c.model(), std::to_string(c.revision()), std::to_string(c.n_sections()),
                    fmt("%.4g", c.objective()), params});
  }
  print_table({"vehicle_id", "model", "revision", "sections", "objective", "parameters"}, rows);
  std::cout << reply.calibrations().size() << " vehicle(s)\n";
}

struct ExportOptions {
  DdsOptions dds;
  std::string out, roads;
};

void run_export(const ExportOptions& o) {
  std::optional<roadfleet::RoadNetwork> net;
  if (!o.roads.empty()) {
    try {
      net = roadfleet::load_road_network(o.roads);
    } catch (const std::exception& e) {
      throw InputError(e.what());
    }
  }
  QueryClient client(load_dds(o.dds));
  const auto sections = client.ask(kind::kSections, {}, timeout_of(o.dds));
  check_reply(sections);
  const auto vehicles = client.ask(kind::kVehicles, {}, timeout_of(o.dds));
  check_reply(vehicles);

  std::vector<roadfleet::SectionExport> section_rows;
  for (const auto& s : sections.profiles())
    section_rows.push_back(roadfleet::to_section_export(roadfleet::services::to_record(s)));
  std::vector<roadfleet::VehicleExport> vehicle_rows;
  for (const auto& c : vehicles.calibrations())
    vehicle_rows.push_back(roadfleet::to_vehicle_export(roadfleet::services::to_record(c)));
  const fs::path out(o.out);
  const auto written = roadfleet::write_export(out, section_rows, vehicle_rows, net ? &*net : nullptr);
  for (const auto& id : written.not_in_network) spdlog::warn("export: section {} is not in {}", id, o.roads);
  if (o.dds.json) {
    std::cout << json{{"out", out.string()},
                      {"sections", written.sections},
                      {"vehicles", written.vehicles},
                      {"geojson_sections", written.geojson_features},
                      {"plots", written.profiles},
                      {"erd_sections", written.erd_sections},
                      {"erd_roads", written.erd_roads},
                      {"iri_intervals", written.iri_intervals},
                      {"point_files", written.point_files}}
                     .dump(2)
              << "\n";
  } else {
    std::cout << "wrote " << written.sections << " sections, " << written.vehicles << " vehicles, "
              << written.profiles << " plots, " << written.erd_sections + written.erd_roads << " ERD files, "
              << written.iri_intervals << " IRI intervals" << (net ? ", sections.geojson, points/" : "") << " to "
              << out.string() << "\n";
  }
}

void run_resolve(const ShowOptions& o) {
  const auto cfg = load_dds(o.dds);
  std::optional<QueryClient> c;
  try {
    c.emplace(cfg, roadfleet::transport::topics::kAdminQueries);
  } catch (const roadfleet::transport::TransportError& e) {
    if (!cfg.security.enabled) throw;
    // Access control refuses the admin writer to a read-only role.
    throw std::runtime_error("resolve is an admin command: DDS Security role '" + cfg.security.role +
                             "' may not write fleet/admin_queries (use --role fleetctl-admin with its certificate): " +
                             e.what());
  }
  QueryClient& client = *c;
  const auto reply =
      client.ask(kind::kResolve, {{std::string(arg::kSectionId), o.section_id}}, timeout_of(o.dds), "fleet solver");
  if (o.dds.json) {
    json profiles = json::array();
    for (const auto& s : reply.profiles()) profiles.push_back(profile_json(s, false));
    std::cout << json{{"status", reply.status()}, {"error", reply.error()}, {"profiles", profiles}}.dump(2) << "\n";
  } else {
    std::cout << "resolve " << o.section_id << ": status " << reply.status()
              << (reply.error().empty() ? "" : " (" + reply.error() + ")") << "\n";
    if (!reply.profiles().empty()) print_sections(reply.profiles());
  }
  check_reply(reply);
}

}  // namespace

void add_dds_commands(CLI::App& app) {
  {
    auto o = std::make_shared<DdsOptions>();
    auto* cmd = app.add_subcommand("status", "services seen on fleet/health: id, kind, state, counters, age");
    add_dds_options(cmd, *o, 2.0);
    cmd->callback([o] { run_status(*o); });
  }
  {
    auto o = std::make_shared<SectionsOptions>();
    auto* cmd = app.add_subcommand("sections", "stored sections (latest revision) from the profile store");
    add_dds_options(cmd, o->dds, 5.0);
    cmd->add_option("--road", o->road, "only this road_id");
    cmd->add_option("--iri-above", o->iri_above, "only IRI above this (m/km)");
    cmd->add_option("--bbox", o->bbox, "min_lat,min_lon,max_lat,max_lon (degrees)");
    cmd->callback([o] { run_sections(*o); });
  }
  {
    auto o = std::make_shared<ShowOptions>();
    auto* cmd = app.add_subcommand("show", "one section's latest profile (or its revision history)");
    add_dds_options(cmd, o->dds, 5.0);
    cmd->add_option("section_id", o->section_id, "e.g. R1/fwd/3")->required();
    cmd->add_flag("--history", o->history, "every stored revision");
    cmd->callback([o] { run_show(*o); });
  }
  {
    auto o = std::make_shared<DdsOptions>();
    auto* cmd = app.add_subcommand("vehicles", "calibrated vehicles from the profile store");
    add_dds_options(cmd, *o, 5.0);
    cmd->callback([o] { run_vehicles(*o); });
  }
  {
    auto o = std::make_shared<ExportOptions>();
    auto* cmd = app.add_subcommand("export", "write sections.csv, profiles/, vehicles.csv, sections.geojson, plots/, erd/, iri/, points/");
    add_dds_options(cmd, o->dds, 10.0);
    cmd->add_option("--out", o->out, "output directory")->required();
    cmd->add_option("--roads", o->roads, "road network GeoJSON (for sections.geojson)")->check(CLI::ExistingFile);
    cmd->callback([o] { run_export(*o); });
  }
  {
    auto o = std::make_shared<ShowOptions>();
    auto* cmd = app.add_subcommand("resolve", "ask the fleet solver to solve a section again now");
    add_dds_options(cmd, o->dds, 10.0);
    cmd->add_option("section_id", o->section_id, "e.g. R1/fwd/3")->required();
    cmd->callback([o] { run_resolve(*o); });
  }
}

}  // namespace fleetctl
