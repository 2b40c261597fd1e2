#!/usr/bin/env bash
# Depot unreachable (issue 9): 4 vehicle-agents (2 passes each, faults_scenario.yaml) run
# for OUTAGE_S seconds (default 25) with a profile-store but no fleet-solver. Their spool
# limit (spool_limit_mb 0.5) holds one pass: the second waits in the source and health
# reports spool_full=1. Mid-outage one agent is SIGKILLed and another SIGTERMed, both
# restarted. Then the solver starts: every agent delivers both passes and exits (done),
# and the fully covered sections hold all 8.
domain_salt=151
source "$(dirname "$0")/lib.sh"
outage_s=${OUTAGE_S:-25}
log "domain $ROADFLEET_DDS_DOMAIN, outage $outage_s s, work dir $work"
write_configs 0.5
simulate "$here/faults_scenario.yaml"
vehicles=(veh-01 veh-02 veh-03 veh-04)
t0=$(date +%s)
start_store
for v in "${vehicles[@]}"; do start_agent "$v" "$work/sc/passes" --exit-when-done; done
all_full='all(c(f"vehicle-agent-{v}", "spool_full") == 1 and c(f"vehicle-agent-{v}", "spooled") == 1 and c(f"vehicle-agent-{v}", "published") == 0 for v in ["veh-01","veh-02","veh-03","veh-04"])'
wait_until 30 "every agent reporting spool_full=1 with one pass spooled" health_is "$all_full"
cp "$work/status.json" "$work/status-outage.json"
sleep $(( outage_s / 2 ))
log "mid-outage: SIGKILL veh-02's agent, SIGTERM veh-03's, restart both"
kill9 veh-02
stop veh-03
start_agent veh-02 "$work/sc/passes" --exit-when-done
start_agent veh-03 "$work/sc/passes" --exit-when-done
sleep $(( outage_s - outage_s / 2 ))
for v in veh-02 veh-03; do grep -q "(1 pending from before)" "$work/agent-$v.log" || fail "$v's restart did not find its spooled pass"; done
wait_until 20 "every agent still holding its pass after the restarts" health_is "$all_full"
grep -q "acked by" "$work"/agent-*.log && fail "a pass was acked without a solver"
t_solver=$(date +%s)
log "outage over after $(( t_solver - t0 )) s: starting the fleet-solver"
start_solver
for v in "${vehicles[@]}"; do
  wait_exit "$v"
  [[ $rc == 0 ]] || fail "agent $v exited with $rc"
done
log "every agent done $(( $(date +%s) - t0 )) s after the start"
full_events=$(grep -c "spool full" "$work"/agent-*.log | awk -F: '{s += $2} END {print s}')
settled() { python3 "$here/check_state.py" "$work" --inner R1/fwd/1,R1/fwd/2,R1/fwd/3 > "$work/check.txt" 2>&1; }
wait_until 180 "the store holding every pass" settled
stop solver
stop store
cat "$work/check.txt"
python3 - "$work/status-outage.json" <<'PY'
import json, sys
for s in sorted(json.load(open(sys.argv[1])), key=lambda s: s["service_id"]):
    if s["service_kind"] == "vehicle-agent":
        c = s["counters"]
        print(f"  during the outage {s['service_id']}: spooled {c['spooled']:g}, spool_bytes {c['spool_bytes']:g}, "
              f"spool_full {c['spool_full']:g}, source_remaining {c['source_remaining']:g}")
PY
log "PASS: $full_events spool-full events logged, all 8 passes delivered after $(( t_solver - t0 )) s without a solver"
keep=0
