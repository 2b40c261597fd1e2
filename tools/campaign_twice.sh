#!/usr/bin/env bash
# Trends through the deployed system: the same road driven in two campaigns, the second on a
# deteriorated road. Starts profile-store and fleet-solver (loopback UDP, a DDS domain from
# the pid unless ROADFLEET_DDS_DOMAIN is set), runs one vehicle-agent per vehicle of the
# first scenario, waits until every section is solved and stored, then the same for the
# later scenario (same road and fleet; later start_utc_date, drive_seed, deteriorated
# sections: libs/scenario scenario.h), and shows how each section's IRI moved:
#   OUT/trend.csv         section_id,iri_first_m_per_km,iri_later_m_per_km,change,revisions,
#                         revision_first,revision_later  (first: the latest revision stored
#                         before the later campaign started; later: the latest one)
#   OUT/history/<section>.json   fleetctl show <section> --history --json
#   OUT/export/           fleetctl export after the later campaign (ERD, IRI intervals, ...)
# and prints `fleetctl show --history` of the sections that changed most.
# The solver solves a section from the passes of its last pass_window_days
# (config/services/fleet-solver.yaml: 30), so the later campaign is not mixed with the first.
#
# tools/campaign_twice.sh [--first S1.yaml] [--later S2.yaml] [--out DIR] [--timeout S]
# Defaults: config/scenario/demo.yaml, config/scenario/demo_deteriorated.yaml, out/twice.
# Needs a build (ROADFLEET_BUILD_DIR, default build/). Exit 0 done, 1 failed, 2 bad arguments.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
first=$root/config/scenario/demo.yaml
later=$root/config/scenario/demo_deteriorated.yaml
out=$root/out/twice
timeout_s=600
while [[ $# -gt 0 ]]; do
  case $1 in
    --first) first=$2 ;; --later) later=$2 ;; --out) out=$2 ;; --timeout) timeout_s=$2 ;;
    *) echo "campaign_twice.sh: unknown argument $1"; exit 2 ;;
  esac
  shift 2
done
build=${ROADFLEET_BUILD_DIR:-$root/build}
fleetctl=$build/tools/fleetctl/fleetctl
store=$build/services/profile-store/profile-store
solver=$build/services/fleet-solver/fleet-solver
agent=$build/services/vehicle-agent/vehicle-agent
for exe in "$fleetctl" "$store" "$solver" "$agent"; do
  [[ -x $exe ]] || { echo "campaign_twice.sh: $exe is not built (tools/build.sh)"; exit 2; }
done
for f in "$first" "$later"; do [[ -f $f ]] || { echo "campaign_twice.sh: $f: no such scenario"; exit 2; }; done
rm -rf "$out"
mkdir -p "$out/logs" "$out/var" "$out/history"
export ROADFLEET_DDS_DOMAIN=${ROADFLEET_DDS_DOMAIN:-$(( ($$ + 57) % 230 ))}
export ROADFLEET_DDS_PROFILE=${ROADFLEET_DDS_PROFILE:-rf_participant_udp_loopback}

pids=() names=()
shutdown() {
  local failed=0 i rc
  for i in "${!pids[@]}"; do kill -TERM "${pids[$i]}" 2>/dev/null || true; done
  for i in "${!pids[@]}"; do
    rc=0; wait "${pids[$i]}" 2>/dev/null || rc=$?
    if [[ $rc != 0 && $rc != 127 ]]; then echo "  ${names[$i]} exited with $rc (log: $out/logs/${names[$i]}.log)"; failed=1; fi
  done
  pids=() names=()
  return $failed
}
trap 'shutdown > /dev/null 2>&1 || true' EXIT
trap 'echo; echo "interrupted: stopping the services"; shutdown || true; exit 130' INT TERM
fail() { echo "FAIL: $*"; exit 1; }

"$fleetctl" simulate --out "$out/first" --config "$first" > "$out/logs/simulate-first.log" 2>&1 || fail "simulate $first"
"$fleetctl" simulate --out "$out/later" --config "$later" > "$out/logs/simulate-later.log" 2>&1 || fail "simulate $later"
cmp -s "$out/first/roads.geojson" "$out/later/roads.geojson" || fail "the two scenarios are not on the same road"
roads=$out/first/roads.geojson
echo "DDS domain $ROADFLEET_DDS_DOMAIN; logs in $out/logs"
"$store" --config "$root/config/services/profile-store.yaml" --db "$out/var/profile-store.sqlite" --roads "$roads" \
  > "$out/logs/profile-store.log" 2>&1 &
pids+=($!) names+=(profile-store)
"$solver" --config "$root/config/services/fleet-solver.yaml" --roads "$roads" --state "$out/var/fleet-solver.sqlite" \
  > "$out/logs/fleet-solver.log" 2>&1 &
pids+=($!) names+=(fleet-solver)

counter() {  # counter JSON NAME: the first value of "NAME" in fleetctl status --json
  grep -o "\"$2\": *[0-9.]*" <<< "$1" | head -n 1 | sed 's/.*: *//; s/\..*//'
}
# campaign NAME SCENARIO DIR: every agent of the scenario publishes its passes (exit when
# acked), then waits until the solver has received them all and is idle, and the store's
# section count is stable.
accepted_before=0
campaign() {
  local name=$1 scenario=$2 dir=$3 v agent_pids=() rc t0=$SECONDS
  local vehicles n_passes
  vehicles=$(ls "$dir/passes" | sed 's/_.*//' | sort -u)
  n_passes=$(ls "$dir/passes" | wc -l)
  for v in $vehicles; do
    "$agent" --config "$root/config/services/vehicle-agent.yaml" --vehicle-id "$v" --source simulate \
      --scenario "$scenario" --spool "$out/var/agent-$name-$v.sqlite" --exit-when-done > "$out/logs/agent-$name-$v.log" 2>&1 &
    agent_pids+=($!)
  done
  for p in "${agent_pids[@]}"; do
    rc=0; wait "$p" || rc=$?
    [[ $rc == 0 ]] || fail "a vehicle agent of the $name campaign exited with $rc (logs in $out/logs)"
  done
  local want=$((accepted_before + n_passes)) stable=0 last=-1 status queue accepted stored
  printf "%s campaign: %s passes of %s vehicles acked; solving" "$name" "$n_passes" "$(echo $vehicles | wc -w)"
  while :; do
    (( SECONDS - t0 > timeout_s )) && { echo; fail "$name campaign: not solved within $timeout_s s"; }
    sleep 2; printf "."
    status=$("$fleetctl" status --json --timeout 3 2>/dev/null) || continue
    queue=$(counter "$status" queue_length); accepted=$(counter "$status" passes_received)
    stored=$("$fleetctl" sections --json --timeout 3 2>/dev/null | grep -c '"section_id"') || continue
    if [[ ${queue:--1} == 0 && ${accepted:-0} -ge $want && $stored -ge 1 && $stored == "$last" ]]; then
      stable=$((stable + 1)); else stable=0; fi
    last=$stored
    (( stable >= 2 )) && break
  done
  accepted_before=$want
  echo " $stored section(s) stored ($((SECONDS - t0)) s)"
}

campaign first "$first" "$out/first"
"$fleetctl" sections --json --timeout 5 > "$out/sections_first.json"
later_started_ns=$(date +%s%N)
campaign later "$later" "$out/later"
"$fleetctl" sections --json --timeout 5 > "$out/sections_later.json"
"$fleetctl" export --out "$out/export" --roads "$roads" --timeout 10 > "$out/logs/export.log" 2>&1 || fail "fleetctl export"

# Each section's history, then the trend table.
for id in $(grep -o '"section_id": *"[^"]*"' "$out/sections_later.json" | sed 's/.*: *"//; s/"$//'); do
  "$fleetctl" show "$id" --history --json --timeout 5 > "$out/history/${id//\//_}.json" || fail "fleetctl show $id --history"
done
python3 - "$out" "$later_started_ns" <<'PY' || fail "trend table"
import csv, glob, json, os, sys
out, later_ns = sys.argv[1], int(sys.argv[2])
rows = []
for path in sorted(glob.glob(os.path.join(out, "history", "*.json"))):
    hist = json.load(open(path))
    before = [h for h in hist if h["updated_unix_ns"] < later_ns]
    if not before:
        continue
    a, b = before[-1], hist[-1]
    rows.append({"section_id": b["section_id"], "iri_first_m_per_km": f'{a["iri_m_per_km"]:.4f}',
                 "iri_later_m_per_km": f'{b["iri_m_per_km"]:.4f}',
                 "change": f'{b["iri_m_per_km"] / a["iri_m_per_km"] - 1:+.3f}' if a["iri_m_per_km"] > 0 else "",
                 "revisions": len(hist), "revision_first": a["revision"], "revision_later": b["revision"]})
with open(os.path.join(out, "trend.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0].keys()) if rows else ["section_id"])
    w.writeheader()
    w.writerows(rows)
print(f"{'section_id':<12} {'IRI first':>9} {'IRI later':>9} {'change':>8} revisions")
for r in rows:
    ch = f'{100 * float(r["change"]):+.1f} %' if r["change"] else ""
    print(f'{r["section_id"]:<12} {r["iri_first_m_per_km"]:>9} {r["iri_later_m_per_km"]:>9} {ch:>8} '
          f'{r["revision_first"]} -> {r["revision_later"]}')
PY
echo
most=$(python3 -c '
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["change"]]
rows.sort(key=lambda r: -abs(float(r["change"])))
print(rows[0]["section_id"] if rows else "")' "$out/trend.csv")
if [[ -n $most ]]; then
  echo "the section that changed most:"
  "$fleetctl" show "$most" --history --timeout 5
fi
echo "stopping the services"
if shutdown; then echo "all services stopped cleanly"; else fail "a service did not stop cleanly"; fi
echo "trend: $out/trend.csv; histories: $out/history/; export: $out/export/"
