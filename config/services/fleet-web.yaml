# fleet-web service (services/fleet-web): read-only web page. Relative paths are relative to this file.
dds_config: ../dds/dds.yaml      # DDS domain and QoS; env ROADFLEET_DDS_DOMAIN etc. override
log_level: info                  # trace|debug|info|warn|error|critical|off
health_period_s: 2               # fleet/health period
fleet_web:
  service_id: fleet-web-1        # fleet/health key; default: dds.yaml services.fleet_web
  bind_address: 127.0.0.1        # local only; a reverse proxy publishes it further
  port: 8642                     # HTTP port (0: any free port, the URL is logged); --port overrides
  roads: ""                      # road network GeoJSON the sections are drawn on (the solver's); --roads overrides
  static_dir: ../../services/fleet-web/web      # the pages (HTML/JS/CSS)
  leaflet_dir: /usr/share/javascript/leaflet    # Debian libjs-leaflet, served as /leaflet/
  tiles_url: ""                  # base map, e.g. https://tile.openstreetmap.org/{z}/{x}/{y}.png; empty: none (offline)
  tiles_attribution: ""
  iri_band_limits_m_per_km: [1.5, 2.7, 4.0, 6.0]   # FHWA good/acceptable (95/170 in/mi), then 4 and 6 m/km
  iri_band_colours: ["#1a9850", "#91cf60", "#fee08b", "#fc8d59", "#d73027"]
  iri_band_labels: [good, acceptable, fair, poor, bad]
  history_timeout_s: 3           # profile-store history query of a section page
  poll_period_s: 2               # pages look for updates this often
