#!/usr/bin/env bash
# fleetctl end to end on a small simulated campaign: simulate, invert one pass with the
# true vehicle, solve offline, evaluate; and the exit codes for bad input.
set -euo pipefail
fleetctl=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cat > "$dir/scenario.yaml" <<YAML
scenario: {road_length_m: 400, max_start_offset_m: 40, vehicles: 3, passes_per_vehicle: 1, sample_rate_hz: 500, seed: 7}
YAML
"$fleetctl" simulate --out "$dir/s" --config "$dir/scenario.yaml"
pass=$(ls "$dir/s/passes"/*.csv | head -1)
"$fleetctl" invert --pass "$pass" --vehicle "$dir/s/truth/vehicles.yaml" --out "$dir/profile.csv" > "$dir/invert.log" 2>&1
# default band limit from the pass's own noise floor (inverse/noise_floor.h)
grep -q "shortest wavelength kept" "$dir/invert.log" || { echo "no band choice logged: $(cat "$dir/invert.log")"; exit 1; }
head -1 "$dir/profile.csv" | grep -qx 't_s,distance_m,axle1_elevation_m,axle2_elevation_m'
rows=$(($(wc -l < "$dir/profile.csv") - 1))
samples=$(grep -vc '^#' "$pass")
[ "$rows" -eq $((samples - 1)) ] || { echo "rows $rows != samples $((samples - 1))"; exit 1; }
# distance starts at 0 and grows
awk -F, 'NR==2 && $2 != "0.0000" {exit 1} NR>2 && $2+0 < prev {exit 1} {prev=$2+0}' "$dir/profile.csv"
"$fleetctl" solve --roads "$dir/s/roads.geojson" --passes "$dir/s/passes" --out "$dir/o"
head -1 "$dir/o/sections.csv" | grep -q '^section_id,road_id,direction,start_m,end_m,n_passes,n_vehicles,iri_m_per_km,iso8608_class' \
  || { echo "sections.csv header: $(head -1 "$dir/o/sections.csv")"; exit 1; }
# the files of docs/formats.md "Offline solve", a profile and plot per solved section
head -1 "$dir/o/vehicles.csv" | grep -q '^vehicle_id,model,'
head -1 "$dir/o/profiles/R1_fwd_1.csv" | grep -q '^chainage_m,elevation_m'
grep -q '"FeatureCollection"' "$dir/o/sections.geojson"
grep -q '</svg>' "$dir/o/plots/R1_fwd_1.svg"
# bad input: exit code 3 and the message names the file and line
echo "not a pass" > "$dir/bad.csv"
set +e
msg=$("$fleetctl" invert --pass "$dir/bad.csv" --vehicle "$dir/s/truth/vehicles.yaml" --out "$dir/x.csv" 2>&1)
rc=$?
set -e
[ $rc -eq 3 ] || { echo "bad pass: exit $rc, expected 3"; exit 1; }
echo "$msg" | grep -q "bad.csv:1" || { echo "message does not name file and line: $msg"; exit 1; }
set +e
msg=$("$fleetctl" invert --pass "$pass" --vehicle "$dir/s/truth/vehicles.yaml" --out "$dir/x.csv" --shortest-wavelength fast 2>&1)
rc=$?
set -e
[ $rc -eq 3 ] || { echo "bad --shortest-wavelength: exit $rc, expected 3"; exit 1; }
echo "$msg" | grep -q "shortest-wavelength.*'fast'" || { echo "message does not name the option: $msg"; exit 1; }
set +e
"$fleetctl" invert --pass "$pass" >/dev/null 2>&1
rc=$?
set -e
[ $rc -eq 2 ] || { echo "usage error: exit $rc, expected 2"; exit 1; }
echo "fleetctl CLI: ok"
