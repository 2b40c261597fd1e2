#!/usr/bin/env bash
# deploy/compose.yaml: builds the depot image (deploy/docker/Dockerfile) and starts
# profile-store, fleet-solver and fleet-web (LAN profile, a private DDS domain); passes when
# every one reports "running" on fleet/health (fleetctl status inside the image) and the
# compose healthchecks turn healthy. Skipped (77) with "docker not available" where there is
# no docker daemon or no compose plugin.
#   compose_test.sh --source-dir REPO --fleetctl EXE
set -euo pipefail
while [[ $# -gt 0 ]]; do
  case $1 in --source-dir) src=$2 ;; --fleetctl) fleetctl=$2 ;; *) echo "unknown argument $1"; exit 2 ;; esac
  shift 2
done
if ! command -v docker > /dev/null || ! docker info > /dev/null 2>&1 || ! docker compose version > /dev/null 2>&1; then
  echo "SKIP: docker not available (needs a running docker daemon and the compose plugin)"; exit 77
fi
work=$(mktemp -d /tmp/rf_compose.XXXXXX)
project=rfdeploy$$
source "$src/tests/harness.sh"
reserve_dds_domain 211
export ROADFLEET_DEPLOY=lan
"$fleetctl" simulate --out "$work/sc" --config "$src/tests/services/faults/faults_scenario.yaml" > "$work/simulate.log" 2>&1
export ROADFLEET_ROADS=$work/sc/roads.geojson
dc() { docker compose -p "$project" -f "$src/deploy/compose.yaml" "$@"; }
cleanup() {
  dc logs --no-color > "$work/compose.log" 2>&1 || true; dc down -v > /dev/null 2>&1 || true; echo "logs in $work"
  release_dds_domain
}
trap cleanup EXIT
t0=$(date +%s)
dc build > "$work/build.log" 2>&1 || { tail -n 30 "$work/build.log"; echo "FAIL: image build"; exit 1; }
echo "image built in $(( $(date +%s) - t0 )) s: $(docker image inspect roadfleet-depot:latest --format '{{.Size}}') bytes"
dc up -d profile-store fleet-solver fleet-web
for _ in $(seq 1 60); do
  healthy=$(dc ps --format '{{.Service}} {{.Health}}' | grep -c " healthy$" || true)
  [[ $healthy == 3 ]] && break
  sleep 5
done
dc ps
[[ $healthy == 3 ]] || { echo "FAIL: $healthy of 3 services healthy"; exit 1; }
dc exec -T fleet-solver fleetctl status --dds /opt/roadfleet/deploy/config/lan/dds.yaml --timeout 3
echo "PASS: 3 depot services healthy $(( $(date +%s) - t0 )) s after the build started"
