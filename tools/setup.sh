#!/usr/bin/env bash
# Installs every Debian package roadfleet needs. Idempotent and non-interactive.
set -euo pipefail
packages=(
  build-essential cmake ninja-build ccache pkg-config
  libfastrtps-dev fastddsgen libfastcdr-dev
  libeigen3-dev libyaml-cpp-dev libspdlog-dev libsqlite3-dev sqlite3
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  libgeographiclib-dev libcli11-dev nlohmann-json3-dev
  cyclonedds-dev cyclonedds-tools
  libboost-dev gnuplot-nox python3
  libcpp-httplib-dev libjs-leaflet chromium   # fleet-web: HTTP server, local map library, browser test
  openssl
  iproute2   # deploy.multihost_lan: network namespaces (ip netns)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
