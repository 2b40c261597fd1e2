# The depot's image (profile-store, fleet-solver, fleet-web, discovery-server, fleetctl), from
# Debian packages only. Build from the repository root:
#   docker build -f deploy/docker/Dockerfile -t roadfleet-depot .
# Stage 1 installs the build dependencies with tools/setup.sh (as CI does) and builds the
# programs; stage 2 is bookworm-slim with only the shared libraries those programs load
# (found with ldd + dpkg -S in stage 1), libjs-leaflet for the web page, and the repository
# layout under /opt/roadfleet (config/, deploy/config/, the web pages) so that the relative
# paths of deploy/config/<profile>/*.yaml hold.
FROM debian:bookworm AS build
COPY tools/setup.sh /src/tools/setup.sh
RUN /src/tools/setup.sh && rm -rf /var/lib/apt/lists/*
COPY . /src
WORKDIR /src
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null \
 && cmake --build /build -j"$(nproc)" --target fleet-solver profile-store fleet-web discovery-server fleetctl
RUN set -eu; mkdir -p /out/bin; \
    for p in services/fleet-solver/fleet-solver services/profile-store/profile-store services/fleet-web/fleet-web \
             services/discovery-server/discovery-server tools/fleetctl/fleetctl; do \
      strip --strip-debug -o /out/bin/$(basename $p) /build/$p; done; \
    for f in $(ldd /out/bin/* | awk '/=> \// {print $3}' | sort -u); do \
      dpkg -S "$f" 2>/dev/null || dpkg -S "$(readlink -f "$f")" 2>/dev/null || dpkg -S "/usr$f" 2>/dev/null \
        || dpkg -S "${f#/usr}"; done | cut -d: -f1 | sort -u > /out/runtime-packages.txt; \
    cat /out/runtime-packages.txt

FROM debian:bookworm-slim AS depot
COPY --from=build /out/runtime-packages.txt /tmp/runtime-packages.txt
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      $(cat /tmp/runtime-packages.txt) libjs-leaflet ca-certificates \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages.txt \
 && useradd --system --home-dir /var/lib/roadfleet --shell /usr/sbin/nologin roadfleet \
 && mkdir -p /var/lib/roadfleet /etc/roadfleet && chown roadfleet:roadfleet /var/lib/roadfleet
COPY --from=build /out/bin/ /opt/roadfleet/bin/
COPY config/ /opt/roadfleet/config/
COPY deploy/config/ /opt/roadfleet/deploy/config/
COPY services/fleet-web/web/ /opt/roadfleet/services/fleet-web/web/
COPY README.md /opt/roadfleet/README.md
ENV PATH=/opt/roadfleet/bin:$PATH ROADFLEET_DEPLOY=lan
USER roadfleet
WORKDIR /var/lib/roadfleet
VOLUME /var/lib/roadfleet
# Each compose service runs one program: command: [fleet-solver, --config, ...].
# Health: a service is healthy when fleetctl sees it "running" on fleet/health.
