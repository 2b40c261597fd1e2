#!/usr/bin/env bash
# README's main command: the fleet demo as the deployed system.
# Sets up, builds, then on loopback (UDP loopback profile, a DDS domain derived from the
# pid) starts profile-store, fleet-solver and one vehicle-agent per vehicle of
# config/scenario/demo.yaml as separate processes; each agent drives the simulated route
# (curved 1 km road, six half-cars of unknown parameters, two passes each, GPS 3 m, SNR
# 100) and publishes its passes; waits until the profiles are stored, prints the section
# table, writes the map (GeoJSON) and plots (fleetctl export), compares with the truth,
# and shuts everything down (SIGTERM, exit codes checked; also on Ctrl-C).
# fleet-web serves the web page of the same services (URL printed; port
# ${ROADFLEET_WEB_PORT:-8642}, any free port if that one is taken); with --keep the store,
# solver and fleet-web keep running after the demo until Ctrl-C.
# If profile-store or fleetctl's DDS commands are not built, falls back to `fleetctl solve`.
# Outputs land in ${ROADFLEET_DEMO_DIR:-out/demo}.
# --secure (or ROADFLEET_DDS_SECURITY=1): the same demo with DDS Security on: certificates,
# signed governance and permissions per role made by tools/security/make_certs.sh into
# OUT/security (unless ROADFLEET_DDS_SECURITY_DIR names one), every participant
# authenticated (PKI-DH), encrypted (AES-GCM) and limited to its role's topics.
# tools/demo.sh --twice: instead, the campaign twice, the second on a deteriorated road, and
# how each section's IRI moved (tools/campaign_twice.sh; outputs in out/twice).
set -euo pipefail
if [[ ${1:-} == --twice ]]; then
  root=$(cd "$(dirname "$0")/.." && pwd)
  "$root/tools/setup.sh"
  "$root/tools/build.sh"
  exec "$root/tools/campaign_twice.sh" "${@:2}"
fi
keep=0 secure=0
case ${ROADFLEET_DDS_SECURITY:-0} in 1|true|on|yes) secure=1 ;; esac
for a in "$@"; do
  case $a in
    --keep) keep=1 ;;
    --secure) secure=1 ;;
    *) echo "usage: tools/demo.sh [--keep] [--secure] | --twice   (--keep: services and the web page stay up until Ctrl-C;"
       echo "       --secure: DDS Security on; --twice: the campaign twice, the second on a deteriorated road)"; exit 2 ;;
  esac
done
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/tools/setup.sh"
"$root/tools/build.sh"
build=${ROADFLEET_BUILD_DIR:-$root/build}
fleetctl=$build/tools/fleetctl/fleetctl
store=$build/services/profile-store/profile-store
solver=$build/services/fleet-solver/fleet-solver
agent=$build/services/vehicle-agent/vehicle-agent
web=$build/services/fleet-web/fleet-web
scenario=$root/config/scenario/demo.yaml
out=${ROADFLEET_DEMO_DIR:-$root/out/demo}
# Secured, every 64 kB fragment of a 1 MB pass is encrypted and the first samples after a
# match can be lost until the keys are exchanged (the agent resends after 30 s): more time.
timeout_s=${ROADFLEET_DEMO_TIMEOUT_S:-$(( secure ? 900 : 300 ))}
rm -rf "$out"
mkdir -p "$out/logs" "$out/var"

"$fleetctl" simulate --out "$out/scenario" --config "$scenario" > "$out/logs/simulate.log" 2>&1
echo "scenario: roads and truth in $out/scenario"

offline() {
  echo "$1: running the same pipeline offline (fleetctl solve) instead of the services"
  "$fleetctl" solve --roads "$out/scenario/roads.geojson" --passes "$out/scenario/passes" --out "$out/solve" \
    --config "$root/config/pipeline.yaml" 2> "$out/logs/solve.log"
  "$fleetctl" evaluate --solve "$out/solve" --truth "$out/scenario/truth" --out "$out/evaluation.csv"
  echo "demo outputs in $out (offline fallback)"
  exit 0
}
[[ -x $store ]] || offline "profile-store is not built"
[[ -x $solver && -x $agent ]] || offline "fleet-solver / vehicle-agent are not built"
"$fleetctl" sections --help > /dev/null 2>&1 || offline "fleetctl has no DDS commands"

export ROADFLEET_DDS_DOMAIN=$(( $$ % 230 ))
export ROADFLEET_DDS_PROFILE=rf_participant_udp_loopback
if [[ $secure == 1 ]]; then
  if [[ -z ${ROADFLEET_DDS_SECURITY_DIR:-} ]]; then
    "$root/tools/security/make_certs.sh" "$out/security" --days 30 | sed 's/^/security: /'
    export ROADFLEET_DDS_SECURITY_DIR=$out/security
  fi
  export ROADFLEET_DDS_SECURITY=1
  unset ROADFLEET_DDS_SECURITY_ROLE  # each program authenticates as its own role
else
  export ROADFLEET_DDS_SECURITY=0
fi
names=() pids=()
shutdown() {  # SIGTERM every service still running, wait, report exit codes
  local failed=0 i rc
  for i in "${!pids[@]}"; do kill -TERM "${pids[$i]}" 2>/dev/null || true; done
  for i in "${!pids[@]}"; do
    rc=0; wait "${pids[$i]}" 2>/dev/null || rc=$?
    if [[ $rc != 0 && $rc != 127 ]]; then echo "  ${names[$i]} exited with $rc (log: $out/logs/${names[$i]}.log)"; failed=1; fi
  done
  pids=() names=()
  return $failed
}
trap 'echo; if [[ ${kept:-0} == 1 ]]; then echo "stopping the services"; shutdown && exit 0; exit 1; fi; echo "interrupted: stopping the services"; shutdown || true; exit 130' INT TERM
trap 'shutdown > /dev/null 2>&1 || true' EXIT
start() {  # start NAME CMD...
  local name=$1; shift
  "$@" > "$out/logs/$name.log" 2>&1 &
  pids+=($!) names+=("$name")
}

echo "DDS domain $ROADFLEET_DDS_DOMAIN (UDP loopback$([[ $secure == 1 ]] && echo ", DDS Security on: $ROADFLEET_DDS_SECURITY_DIR")); logs in $out/logs"
start profile-store "$store" --config "$root/config/services/profile-store.yaml" --db "$out/var/profile-store.sqlite" \
  --roads "$out/scenario/roads.geojson"
start fleet-solver "$solver" --config "$root/config/services/fleet-solver.yaml" --roads "$out/scenario/roads.geojson" \
  --state "$out/var/fleet-solver.sqlite"
web_url=""
start_web() {  # start_web PORT: fleet-web on PORT; sets web_url once it serves
  start fleet-web "$web" --config "$root/config/services/fleet-web.yaml" --roads "$out/scenario/roads.geojson" --port "$1"
  local i
  for i in $(seq 1 100); do
    web_url=$(grep -o 'serving http://[^ ]*' "$out/logs/fleet-web.log" 2>/dev/null | sed 's/serving //') || true
    [[ -n $web_url ]] && return 0
    kill -0 "${pids[-1]}" 2>/dev/null || break
    sleep 0.1
  done
  return 1
}
if [[ -x $web ]]; then
  if ! start_web "${ROADFLEET_WEB_PORT:-8642}"; then
    rc=0; wait "${pids[-1]}" 2>/dev/null || rc=$?
    unset 'pids[-1]' 'names[-1]'
    mv "$out/logs/fleet-web.log" "$out/logs/fleet-web-first.log"
    start_web 0 || echo "fleet-web did not start (log: $out/logs/fleet-web.log)"
  fi
  [[ -n $web_url ]] && echo "web page: $web_url (map, sections, fleet; updates live)"
fi
vehicles=$(ls "$out/scenario/passes" | sed 's/_.*//' | sort -u)
agent_pids=()
for v in $vehicles; do
  "$agent" --config "$root/config/services/vehicle-agent.yaml" --vehicle-id "$v" --source simulate \
    --scenario "$scenario" --spool "$out/var/agent-$v.sqlite" --exit-when-done > "$out/logs/agent-$v.log" 2>&1 &
  agent_pids+=($!)
done
echo "started profile-store, fleet-solver and $(echo $vehicles | wc -w) vehicle agents: $(echo $vehicles)"
t0=$SECONDS
for p in "${agent_pids[@]}"; do
  rc=0; wait "$p" || rc=$?
  [[ $rc == 0 ]] || { echo "a vehicle agent failed ($rc); see $out/logs"; exit 1; }
done
echo "every pass published and acked by the solver ($((SECONDS - t0)) s)"

# Wait until the solver is idle (queue empty twice in a row) and the store holds a
# profile for every section the solver has data for.
printf "waiting for the profiles"
stable=0 last=-1
while :; do
  if (( SECONDS - t0 > timeout_s )); then echo; echo "timeout after $timeout_s s"; exit 1; fi
  sleep 2; printf "."
  status=$("$fleetctl" status --json --timeout 3 2>/dev/null) || continue
  # (plain grep on the JSON: no jq/python needed on a fresh machine)
  queue=$(grep -o '"queue_length": *[0-9.]*' <<< "$status" | head -n 1 | sed 's/.*: *//; s/\..*//')
  with_data=$(grep -o '"sections_with_data": *[0-9.]*' <<< "$status" | head -n 1 | sed 's/.*: *//; s/\..*//')
  queue=${queue:--1} with_data=${with_data:-0}
  stored=$("$fleetctl" sections --json --timeout 3 2>/dev/null | grep -c '"section_id"') || continue
  if [[ $queue == 0 && $stored -ge 1 && $stored == "$last" ]]; then stable=$((stable + 1)); else stable=0; fi
  last=$stored
  if (( stable >= 2 )) && (( stored >= with_data || stable >= 4 )); then break; fi
done
echo " $stored section(s) stored ($((SECONDS - t0)) s after the agents started)"
echo
"$fleetctl" sections --timeout 5
echo
"$fleetctl" export --out "$out/export" --roads "$out/scenario/roads.geojson" --timeout 10 > "$out/logs/export.log" 2>&1
echo "map: $out/export/sections.geojson; plots: $out/export/plots/; CSV: $out/export/sections.csv"
echo "accuracy against the simulated truth:"
"$fleetctl" evaluate --solve "$out/export" --truth "$out/scenario/truth" --out "$out/evaluation.csv" | tail -n 2
echo
"$fleetctl" status --timeout 3 || true
if [[ $secure == 1 ]]; then  # what an outsider gets: an unsecured participant sees no service
  if ROADFLEET_DDS_SECURITY=0 "$fleetctl" status --timeout 3 > "$out/logs/unsecured-status.log" 2>&1; then
    echo "security: an unsecured fleetctl saw the services (log: $out/logs/unsecured-status.log)"; exit 1
  fi
  echo "security: an unsecured fleetctl sees no service ($(grep -o 'no services seen[^;]*' "$out/logs/unsecured-status.log" | head -n 1))"
fi
if [[ $keep == 1 ]]; then
  kept=1
  echo "--keep: profile-store, fleet-solver${web_url:+ and fleet-web} keep running${web_url:+; web page: $web_url}. Ctrl-C stops them."
  while :; do sleep 3600 & wait $! || true; done
fi
[[ -n $web_url ]] && echo "web page $web_url stops with the services (tools/demo.sh --keep keeps them up)"
echo "stopping the services"
if shutdown; then echo "all services stopped cleanly"; else echo "a service did not stop cleanly"; exit 1; fi
echo "demo outputs in $out"
