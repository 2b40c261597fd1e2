# The depot: profile-store, fleet-solver, fleet-web (+ discovery-server for cellular) from the
# image of deploy/docker/Dockerfile. From the repository root:
#   ROADFLEET_ROADS=/path/roads.geojson docker compose -f deploy/compose.yaml up -d --build          # LAN
#   ROADFLEET_DEPLOY=cellular ROADFLEET_DDS_DISCOVERY_SERVER=depot.example.net:11811 \
#     docker compose -f deploy/compose.yaml --profile cellular up -d --build                         # cellular
# Host networking: DDS discovery (multicast on a LAN) and the TCP ports of the cellular profile
# (11811-11814) are the host's, so vehicles reach the depot as they would without containers.
# State (SQLite) is in named volumes; the road network is mounted read-only.
x-depot: &depot
  image: roadfleet-depot:latest
  build:
    context: ..
    dockerfile: deploy/docker/Dockerfile
  network_mode: host
  restart: on-failure
  volumes:
    - ${ROADFLEET_ROADS:-./roads.geojson}:/etc/roadfleet/roads.geojson:ro
  healthcheck:
    # Healthy: fleetctl sees this service (SERVICE_ID) "running" on fleet/health. Each check's
    # fleetctl listens on its own TCP port (HEALTH_TCP_PORT; the cellular profile needs one).
    test: ["CMD-SHELL", "ROADFLEET_DDS_TCP_PORT=$${HEALTH_TCP_PORT} fleetctl status --timeout 3 --dds /opt/roadfleet/deploy/config/$${ROADFLEET_DEPLOY}/dds.yaml | grep -Eq \"^$${SERVICE_ID} +[a-z-]+ +running\""]
    interval: 15s
    timeout: 10s
    retries: 5
    start_period: 10s

services:
  discovery-server:
    <<: *depot
    profiles: [cellular]
    environment: {SERVICE_ID: discovery-server-1, HEALTH_TCP_PORT: 11821, ROADFLEET_DEPLOY: cellular,
                  ROADFLEET_DDS_DOMAIN: "${ROADFLEET_DDS_DOMAIN:-42}",
                  ROADFLEET_DDS_DISCOVERY_SERVER: "${ROADFLEET_DDS_DISCOVERY_SERVER:-127.0.0.1:11811}"}
    command: ["discovery-server", "--config", "/opt/roadfleet/deploy/config/cellular/discovery-server.yaml"]
  profile-store:
    <<: *depot
    environment: {SERVICE_ID: profile-store-1, HEALTH_TCP_PORT: 11822, ROADFLEET_DEPLOY: "${ROADFLEET_DEPLOY:-lan}",
                  ROADFLEET_DDS_DOMAIN: "${ROADFLEET_DDS_DOMAIN:-42}",
                  ROADFLEET_DDS_DISCOVERY_SERVER: "${ROADFLEET_DDS_DISCOVERY_SERVER:-127.0.0.1:11811}"}
    command: ["sh", "-c", "exec profile-store --config /opt/roadfleet/deploy/config/$${ROADFLEET_DEPLOY}/profile-store.yaml --db /var/lib/roadfleet/profile-store/profile-store.sqlite"]
    volumes:
      - ${ROADFLEET_ROADS:-./roads.geojson}:/etc/roadfleet/roads.geojson:ro
      - store-state:/var/lib/roadfleet/profile-store
  fleet-solver:
    <<: *depot
    environment: {SERVICE_ID: fleet-solver-1, HEALTH_TCP_PORT: 11823, ROADFLEET_DEPLOY: "${ROADFLEET_DEPLOY:-lan}",
                  ROADFLEET_DDS_DOMAIN: "${ROADFLEET_DDS_DOMAIN:-42}",
                  ROADFLEET_DDS_DISCOVERY_SERVER: "${ROADFLEET_DDS_DISCOVERY_SERVER:-127.0.0.1:11811}"}
    depends_on: [profile-store]
    command: ["sh", "-c", "exec fleet-solver --config /opt/roadfleet/deploy/config/$${ROADFLEET_DEPLOY}/fleet-solver.yaml --state /var/lib/roadfleet/fleet-solver/fleet-solver.sqlite"]
    volumes:
      - ${ROADFLEET_ROADS:-./roads.geojson}:/etc/roadfleet/roads.geojson:ro
      - solver-state:/var/lib/roadfleet/fleet-solver
  fleet-web:
    <<: *depot
    environment: {SERVICE_ID: fleet-web-1, HEALTH_TCP_PORT: 11824, ROADFLEET_DEPLOY: "${ROADFLEET_DEPLOY:-lan}",
                  ROADFLEET_DDS_DOMAIN: "${ROADFLEET_DDS_DOMAIN:-42}",
                  ROADFLEET_DDS_DISCOVERY_SERVER: "${ROADFLEET_DDS_DISCOVERY_SERVER:-127.0.0.1:11811}"}
    depends_on: [profile-store]
    command: ["sh", "-c", "exec fleet-web --config /opt/roadfleet/deploy/config/$${ROADFLEET_DEPLOY}/fleet-web.yaml --bind $${FLEET_WEB_BIND:-127.0.0.1}"]

volumes:
  store-state:
  solver-state:
