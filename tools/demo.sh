#!/usr/bin/env bash
# README's main command: a fleet demo on the embedded default scenario.
# Sets up, builds, simulates a campaign (curved 1 km road, six half-cars of unknown
# parameters, two passes each, GPS 3 m, SNR 100), solves it and prints the sections.
# Outputs land in ${ROADFLEET_DEMO_DIR:-out/demo}.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/tools/setup.sh"
"$root/tools/build.sh"
bin=${ROADFLEET_BUILD_DIR:-$root/build}/tools/fleetctl/fleetctl
out=${ROADFLEET_DEMO_DIR:-$root/out/demo}
rm -rf "$out"
mkdir -p "$out"
"$bin" simulate --out "$out/scenario" --config "$root/config/scenario/demo.yaml"
if "$bin" solve --help >/dev/null 2>&1; then
  "$bin" solve --roads "$out/scenario/roads.geojson" --passes "$out/scenario/passes" --out "$out/solve" \
    --config "$root/config/pipeline.yaml"
  if "$bin" evaluate --help >/dev/null 2>&1; then
    "$bin" evaluate --solve "$out/solve" --truth "$out/scenario/truth" --out "$out/evaluation.csv"
  fi
else
  # Until the section pipeline lands: invert every pass with the true parameters.
  for pass in "$out/scenario/passes"/*.csv; do
    "$bin" invert --pass "$pass" --vehicle "$out/scenario/truth/vehicles.yaml" \
      --out "$out/$(basename "$pass" .csv)_profile.csv"
  done
fi
echo "demo outputs in $out"
