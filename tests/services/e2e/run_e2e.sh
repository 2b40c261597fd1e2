#!/usr/bin/env bash
# End-to-end service test on loopback: profile-store, fleet-solver and one vehicle-agent
# per vehicle of small_scenario.yaml (500 m road, 4 half-cars, 500 Hz) as separate
# processes on a unique DDS domain. Checks
#  1. agent restart: veh-01's agent spools its pass with no solver running, is stopped
#     (SIGTERM, exit 0), restarted with an EMPTY source and must resend the spooled pass;
#  2. the profiles stored (fleetctl sections --json): the 3 fully covered sections, 4 vehicles;
#  3. accuracy against the scenario truth through the services (fleetctl export + evaluate):
#     median band correlation >= 0.85 and worst IRI error <= 15 % (offline solve of the same
#     campaign: correlation 0.93-0.97, IRI error 4-6 %);
#  4. a Cyclone DDS late joiner receives fleet/section_profiles with the values fleetctl shows;
#  5. clean shutdown: every process exits 0 on SIGTERM.
# Every part is required (built by tests/services/e2e/CMakeLists.txt): a missing one fails.
source "$(dirname "$0")/../../harness.sh"
harness_init e2e 31 "fleetctl solver agent store cyclone" "" "$@"
wait_log() {  # wait_log FILE PATTERN SECONDS
  for _ in $(seq 1 $(( $3 * 10 ))); do grep -q "$2" "$1" 2>/dev/null && return 0; sleep 0.1; done
  fail "'$2' not seen in $1 within $3 s"
}
scenario=$src/tests/services/e2e/small_scenario.yaml
echo "domain $ROADFLEET_DDS_DOMAIN, work dir $work"
"$fleetctl" simulate --out "$work/sc" --config "$scenario" > "$work/simulate.log" 2>&1
mkdir -p "$work/empty"

"$store" --config "$src/config/services/profile-store.yaml" --db "$work/store.sqlite" > "$work/store.log" 2>&1 &
store_pid=$!; pids+=("$store_pid")

# 1. agent of veh-01 without a solver: spools, is stopped with its pass unacked.
"$agent" --config "$src/config/services/vehicle-agent.yaml" --vehicle-id veh-01 --source "$work/sc/passes" \
  --spool "$work/agent-veh-01.sqlite" > "$work/agent-veh-01-first.log" 2>&1 &
a1=$!; pids+=("$a1")
wait_log "$work/agent-veh-01-first.log" "spooled" 20
sleep 0.5
stop "$a1" "vehicle-agent veh-01 (first run)"
grep -q "acked by" "$work/agent-veh-01-first.log" && fail "veh-01 acked without a solver"

"$solver" --config "$src/config/services/fleet-solver.yaml" --roads "$work/sc/roads.geojson" \
  --state "$work/solver.sqlite" > "$work/solver.log" 2>&1 &
solver_pid=$!; pids+=("$solver_pid")

agents=()
"$agent" --config "$src/config/services/vehicle-agent.yaml" --vehicle-id veh-01 --source "$work/empty" \
  --spool "$work/agent-veh-01.sqlite" --exit-when-done > "$work/agent-veh-01.log" 2>&1 &
agents+=($!); pids+=($!)
for v in veh-02 veh-03 veh-04; do
  "$agent" --config "$src/config/services/vehicle-agent.yaml" --vehicle-id $v --source simulate \
    --scenario "$scenario" --spool "$work/agent-$v.sqlite" --exit-when-done > "$work/agent-$v.log" 2>&1 &
  agents+=($!); pids+=($!)
done
for p in "${agents[@]}"; do
  rc=0; wait "$p" || rc=$?
  [[ $rc == 0 ]] || fail "an agent exited with $rc"
done
grep -q "(1 pending from before)" "$work/agent-veh-01.log" || fail "veh-01 restart did not find its spooled pass"
grep -q "pass veh-01@.* acked" "$work/agent-veh-01.log" || fail "veh-01's spooled pass was not resent and acked"
echo "agent restart: spooled pass resent from the spool and acked"

# 2. wait for the 3 fully covered sections with 4 vehicles in the store.
ok=0
for _ in $(seq 1 60); do
  if "$fleetctl" sections --json --timeout 3 > "$work/sections.json" 2> "$work/fleetctl.log"; then
    n=$(python3 -c 'import json,sys; print(sum(s["n_vehicles"] == 4 for s in json.load(open(sys.argv[1]))))' "$work/sections.json")
    [[ $n -ge 3 ]] && { ok=1; break; }
  fi
  sleep 1
done
[[ $ok == 1 ]] || fail "3 sections with 4 vehicles not stored within 60 s: $(cat "$work/sections.json" 2>/dev/null | head -c 400)"
"$fleetctl" sections --timeout 3

# 3. accuracy through the services.
"$fleetctl" export --out "$work/export" --roads "$work/sc/roads.geojson" --timeout 5 > "$work/export.log" 2>&1 \
  || fail "fleetctl export failed"
"$fleetctl" evaluate --solve "$work/export" --truth "$work/sc/truth" --out "$work/evaluation.csv" | tee "$work/evaluate.log"
python3 - "$work/evaluation.csv" <<'PY' || fail "accuracy below the thresholds"
import csv, statistics, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["band_correlation"] not in ("", "nan")]
corr = [float(r["band_correlation"]) for r in rows]
iri = [float(r["iri_error"]) for r in rows]
print(f"{len(rows)} sections: median band correlation {statistics.median(corr):.3f}, "
      f"worst IRI error {100 * max(iri):.1f} %")
sys.exit(0 if len(rows) >= 3 and statistics.median(corr) >= 0.85 and max(iri) <= 0.15 else 1)
PY

# 4. Cyclone DDS late joiner vs fleetctl. The store may have taken a section more since the
# snapshot above (sections solved a few ms apart): the peer waits for as many sections as
# that snapshot held and is compared with a snapshot taken after it.
expected=$(python3 -c 'import json,sys; print(len(json.load(open(sys.argv[1]))))' "$work/sections.json")
CYCLONEDDS_URI="file://$src/tests/interop/cyclonedds_loopback.xml" "$cyclone" "$ROADFLEET_DDS_DOMAIN" \
  "$expected" 30 > "$work/cyclone.txt" || fail "Cyclone late joiner: $(cat "$work/cyclone.txt")"
"$fleetctl" sections --json --timeout 3 > "$work/sections_after.json" 2>> "$work/fleetctl.log" \
  || fail "fleetctl sections after the Cyclone peer failed"
python3 - "$work/sections_after.json" "$work/cyclone.txt" "$expected" <<'PY' || fail "Cyclone values differ from fleetctl's"
import json, sys
stored = {s["section_id"]: s for s in json.load(open(sys.argv[1]))}
seen = 0
for line in open(sys.argv[2]):
    sid, rev, iri, n, veh, _ = line.split()
    s = stored[sid]
    assert int(rev) == s["revision"] and int(n) == s["n_samples"] and int(veh) == s["n_vehicles"], line
    assert abs(float(iri) - s["iri_m_per_km"]) <= 1e-12 * max(1.0, s["iri_m_per_km"]), line
    seen += 1
assert seen == int(sys.argv[3]), (seen, sys.argv[3])
print(f"Cyclone DDS late joiner: {seen} sections, revision/IRI/samples/vehicles equal to fleetctl's")
PY

# 5. clean shutdown.
stop "$solver_pid" fleet-solver
stop "$store_pid" profile-store
pids=()
keep=0
echo "PASS"
