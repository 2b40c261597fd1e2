#!/usr/bin/env bash
# DDS Security test (CTest label "security"): profile-store, fleet-solver and one
# vehicle-agent per vehicle of tests/services/e2e/small_scenario.yaml run secured
# (tools/security/make_certs.sh into a temporary run directory, ROADFLEET_DDS_SECURITY=1)
# on a unique loopback domain. Checks
#  1. a secured end-to-end run: every agent's passes acked, the 3 fully covered sections
#     with 4 vehicles stored and read back by a read-only fleetctl;
#  2. a participant without security, and one with a certificate of another fleet's CA,
#     discover no endpoint, read no sample and get no reply (this fleet's own read-only
#     role, same probe, does: the control);
#  3. the vehicle-agent certificate cannot publish section profiles (its writer is
#     refused), and another fleet's solver certificate publishes to nobody (no reader
#     matched, the store does not have the section);
#  4. a read-only fleetctl cannot `resolve` (exit 1, the admin topic is refused);
#     fleetctl-admin can (status 0);
#  5. clean shutdown: every service exits 0 on SIGTERM.
# Prints the probes' figures.
source "$(dirname "$0")/../harness.sh"
harness_init security 53 "fleetctl solver agent store probe" "" "$@"
harness_log_lines=12
command -v openssl > /dev/null || { echo "run_security.sh: openssl missing (tools/setup.sh installs it)"; exit 2; }
export ROADFLEET_DDS_PROFILE=rf_participant_udp_loopback
unset ROADFLEET_DDS_SECURITY_ROLE
field() { sed -n "s/.*\b$1=\([0-9]*\).*/\1/p" <<< "$2"; }  # field NAME LINE
probe() {  # probe LOG ARGS...: the probe's result line (its output and Fast DDS's log kept in LOG)
  local log=$1; shift
  "$probe" --dds "$dds" "$@" > "$log" 2>&1 || fail "probe $* failed: $(tail -n 3 "$log")"
  grep -E '^(participants_discovered|refused|written)' "$log" | tail -n 1
}

"$src/tools/security/make_certs.sh" "$work/pki" --days 2 > "$work/make_certs.log" 2>&1 || fail "make_certs.sh failed"
"$src/tools/security/make_certs.sh" "$work/foreign" --days 2 --org intruder > "$work/make_certs_foreign.log" 2>&1 \
  || fail "make_certs.sh (foreign fleet) failed"
export ROADFLEET_DDS_SECURITY=1 ROADFLEET_DDS_SECURITY_DIR=$work/pki
dds=$src/config/dds/dds.yaml
scenario=$src/tests/services/e2e/small_scenario.yaml
echo "domain $ROADFLEET_DDS_DOMAIN, secured with $work/pki"
"$fleetctl" simulate --out "$work/sc" --config "$scenario" > "$work/simulate.log" 2>&1

# 1. secured end-to-end run.
"$store" --config "$src/config/services/profile-store.yaml" --db "$work/store.sqlite" > "$work/store.log" 2>&1 &
store_pid=$!; pids+=("$store_pid")
"$solver" --config "$src/config/services/fleet-solver.yaml" --roads "$work/sc/roads.geojson" \
  --state "$work/solver.sqlite" > "$work/solver.log" 2>&1 &
solver_pid=$!; pids+=("$solver_pid")
agents=()
for v in veh-01 veh-02 veh-03 veh-04; do
  "$agent" --config "$src/config/services/vehicle-agent.yaml" --vehicle-id $v --source simulate \
    --scenario "$scenario" --spool "$work/agent-$v.sqlite" --exit-when-done > "$work/agent-$v.log" 2>&1 &
  agents+=($!); pids+=($!)
done
t0=$SECONDS
for p in "${agents[@]}"; do
  rc=0; wait "$p" || rc=$?
  [[ $rc == 0 ]] || fail "an agent exited with $rc"
done
grep -q "authenticated as role 'vehicle-agent'" "$work/agent-veh-01.log" || fail "the agent did not run secured"
grep -q "authenticated as role 'fleet-solver'" "$work/solver.log" || fail "the solver did not run secured"
echo "secured: 4 agents' passes acked by the solver ($((SECONDS - t0)) s)"
ok=0
for _ in $(seq 1 60); do
  if "$fleetctl" sections --json --timeout 3 > "$work/sections.json" 2> "$work/fleetctl.log"; then
    n=$(python3 -c 'import json,sys; print(sum(s["n_vehicles"] == 4 for s in json.load(open(sys.argv[1]))))' "$work/sections.json")
    [[ $n -ge 3 ]] && { ok=1; break; }
  fi
  sleep 1
done
[[ $ok == 1 ]] || fail "3 sections with 4 vehicles not stored within 60 s (secured): $(head -c 300 "$work/sections.json" 2>/dev/null)"
stored=$(python3 -c 'import json,sys; print(len(json.load(open(sys.argv[1]))))' "$work/sections.json")
section=$(python3 -c 'import json,sys; print(sorted(s["section_id"] for s in json.load(open(sys.argv[1])))[0])' "$work/sections.json")
echo "secured: $stored sections stored, read by the read-only fleetctl ($((SECONDS - t0)) s)"

# 2. outsiders see nothing; the control (this fleet's fleetctl role) sees the fleet.
control=$(probe "$work/probe-control.log" listen 6)
echo "probe, own fleetctl certificate:      $control"
none=$(ROADFLEET_DDS_SECURITY=0 probe "$work/probe-unsecured.log" listen 6)
echo "probe, no security:                   $none"
foreign=$(ROADFLEET_DDS_SECURITY_DIR=$work/foreign probe "$work/probe-foreign.log" listen 6)
echo "probe, certificate of another CA:     $foreign"
(( $(field matched_writers "$control") > 0 && $(field samples "$control") > 0 && $(field replies "$control") > 0 )) \
  || fail "control probe saw nothing: the outsider checks below would prove nothing"
for line in "$none" "$foreign"; do
  for f in matched_writers matched_readers samples replies authorized; do
    [[ $(field $f "$line") == 0 ]] || fail "an outsider got $f=$(field $f "$line"): $line"
  done
done
echo "outsiders: no endpoint matched, no sample read, no reply"

# 3. publishing section profiles without the right.
as_agent=$(ROADFLEET_DDS_SECURITY_ROLE=vehicle-agent probe "$work/probe-agent.log" publish-profile 3)
echo "vehicle-agent certificate publishing fleet/section_profiles: ${as_agent:0:160}"
[[ $as_agent == refused:* ]] || fail "the agent certificate could create a section-profile writer: $as_agent"
intruder=$(ROADFLEET_DDS_SECURITY_DIR=$work/foreign ROADFLEET_DDS_SECURITY_ROLE=fleet-solver \
  probe "$work/probe-intruder.log" publish-profile 4)
echo "another fleet's fleet-solver certificate publishing: $intruder"
[[ $(field matched_readers "$intruder") == 0 ]] || fail "a foreign solver's writer matched a reader: $intruder"
rc=0; "$fleetctl" show INTRUDER/fwd/0 --timeout 3 > "$work/intruder_show.txt" 2>&1 || rc=$?
[[ $rc == 1 ]] && grep -qi "not found" "$work/intruder_show.txt" || fail "the store answered for INTRUDER/fwd/0: $(cat "$work/intruder_show.txt")"
echo "the store has no INTRUDER/fwd/0"

# 4. resolve: read-only refused, admin allowed.
rc=0; "$fleetctl" resolve "$section" --timeout 5 > "$work/resolve_ro.txt" 2>&1 || rc=$?
[[ $rc == 1 ]] || fail "read-only fleetctl resolve exited $rc (expected 1): $(cat "$work/resolve_ro.txt")"
grep -q "admin command" "$work/resolve_ro.txt" || fail "read-only resolve: unexpected message: $(cat "$work/resolve_ro.txt")"
echo "read-only fleetctl resolve $section: exit 1, $(grep -o "resolve is an admin command[^:]*" "$work/resolve_ro.txt")"
rc=0; "$fleetctl" resolve "$section" --role fleetctl-admin --timeout 60 > "$work/resolve_admin.txt" 2>&1 || rc=$?
[[ $rc == 0 ]] || fail "fleetctl-admin resolve exited $rc: $(cat "$work/resolve_admin.txt")"
echo "fleetctl-admin resolve $section: $(head -n 1 "$work/resolve_admin.txt")"

# 5. clean shutdown.
stop "$solver_pid" fleet-solver
stop "$store_pid" profile-store
pids=()
keep=0
echo "PASS"
