#!/usr/bin/env bash
# Scale-out on DDS (issue 10, docs/decisions.md D26): three fleet-solvers (share_by section)
# and two profile-stores on loopback, 4 vehicle-agents (scaleout_scenario.yaml: 12 passes,
# sent in two waves). Mid-way through the second wave fleet-solver-2 and profile-store-1
# are SIGKILLed. Checks (check_scaleout.py): every pass accepted in its spool and acked by
# exactly one solver ("ack written" lines over all solver logs); no section published twice
# from the same pass set (the pass-set digest in the solve log lines) nor under one revision
# twice; the sections and IRIs of the surviving store equal the offline `fleetctl solve` of
# the same passes (same sections, same pass counts, IRI within SCALEOUT_IRI_TOL, default
# 0.05 relative); both stores answered queries while both were alive; the killed store,
# restarted, catches up with the latest revision of every section. Prints the figures.
domain_salt=89
source "$(dirname "$0")/../faults/lib.sh"
here_so=$src/tests/services/scaleout
tol=${SCALEOUT_IRI_TOL:-0.05}
log "domain $ROADFLEET_DDS_DOMAIN, work dir $work"
write_configs  # agent.yaml (and single-instance files not used here)
for i in 1 2; do
  cat > "$work/store-$i.yaml" <<Y
dds_config: $src/config/dds/dds.yaml
log_level: info
health_period_s: 1
profile_store:
  service_id: profile-store-$i
  db_path: $work/store-$i.sqlite
  share_queries: true
Y
done
for i in 1 2 3; do
  cat > "$work/solver-$i.yaml" <<Y
dds_config: $src/config/dds/dds.yaml
log_level: info
health_period_s: 1
fleet_solver:
  service_id: fleet-solver-$i
  pipeline_config: $src/config/pipeline.yaml
  state_db: $work/solver-$i.sqlite
  debounce_s: 2.0
  chunk_timeout_s: 30
  revision_sync_s: 3
  share_by: section
Y
done
simulate "$here_so/scaleout_scenario.yaml"
# Wave 1: each vehicle's earliest pass; wave 2: all of them (the spools skip what was acked).
mkdir -p "$work/wave1"
for v in veh-01 veh-02 veh-03 veh-04; do
  f=$(grep -l "^# vehicle_id=$v\$" "$work"/sc/passes/*.csv | while read -r p; do
        echo "$(grep -m1 '^# start_utc=' "$p") $p"; done | sort | head -1 | cut -d' ' -f2)
  cp "$f" "$work/wave1/"
done
log "$(ls "$work"/sc/passes | wc -l) passes, wave 1: $(ls "$work"/wave1 | wc -l)"

start_store_i() { start "store-$1" "$work/store-$1.log" -- "$store" --config "$work/store-$1.yaml"; }
start_solver_i() {
  start "solver-$1" "$work/solver-$1.log" -- "$solver" --config "$work/solver-$1.yaml" --roads "$work/sc/roads.geojson"
}
t0=$(date +%s.%N)
start_store_i 1; start_store_i 2
for i in 1 2 3; do start_solver_i "$i"; done
wait_until 60 "three solvers and two stores seeing each other" health_is \
  "all(c(f'fleet-solver-{i}', 'share_members') == 3 for i in (1, 2, 3)) and all(c(f'profile-store-{i}', 'share_members') == 2 for i in (1, 2))"
log "3 solvers and 2 stores see each other"

run_wave() {  # run_wave SOURCE: one agent per vehicle, each exits once all its passes are acked
  for v in veh-01 veh-02 veh-03 veh-04; do start_agent "$v" "$1" --exit-when-done; done
}
wait_agents() {
  for v in veh-01 veh-02 veh-03 veh-04; do wait_exit "$v"; [[ $rc == 0 ]] || fail "agent $v exited with $rc"; done
}
run_wave "$work/wave1"
wait_agents
log "wave 1 acked"
wait_until 90 "a first profile in the stores" bash -c "'$fleetctl' sections --json --timeout 3 | grep -q section_id"
# Both stores share the queries: ask a few times; each leaves some to the other.
for _ in $(seq 1 12); do "$fleetctl" sections --json --timeout 5 > /dev/null || fail "fleetctl sections"; done
health_is "all(c(f'profile-store-{i}', 'queries_left_to_others') > 0 for i in (1, 2))" ||
  fail "the two stores did not share the queries: $(cat "$work/status.json")"
log "queries shared: $(python3 -c "import json; s={x['service_id']: x['counters'] for x in json.load(open('$work/status.json'))}; print(', '.join(f'{k} left {int(v[\"queries_left_to_others\"])}' for k, v in sorted(s.items()) if k.startswith('profile-store')))")"

log "wave 2"
run_wave "$work/sc/passes"
sleep 2
t_kill=$(date +%s.%N)
log "SIGKILL fleet-solver-2 and profile-store-1"
kill9 solver-2
kill9 store-1
wait_agents
log "wave 2 acked, $(python3 -c "print(f'{$(date +%s.%N) - $t_kill:.1f}')") s after the kills"
# Settled: the two solvers idle twice in a row, a debounce apart.
idle() { health_is "all(c(f'fleet-solver-{i}', 'queue_length') == 0 for i in (1, 3))"; }
wait_until 120 "the surviving solvers idle" idle
sleep 3
wait_until 120 "the surviving solvers idle (again)" idle
t_settled=$(date +%s.%N)
log "settled $(python3 -c "print(f'{$t_settled - $t_kill:.1f}')") s after the kills"
"$fleetctl" sections --json --timeout 10 > "$work/sections.json" || fail "fleetctl sections"
# The killed store, restarted, catches up from the transient-local state.
start_store_i 1
wait_until 60 "profile-store-1 back" health_is "c('profile-store-1', 'share_members') == 2"
sleep 4
"$fleetctl" solve --roads "$work/sc/roads.geojson" --passes "$work/sc/passes" --out "$work/ref" --config "$src/config/pipeline.yaml" \
  --no-progress > "$work/ref_solve.log" 2>&1 || fail "fleetctl solve"
for n in solver-1 solver-3 store-1 store-2; do stop "$n"; done
for v in veh-01 veh-02 veh-03 veh-04; do :; done
python3 "$here_so/check_scaleout.py" "$work" --tol "$tol" --kill-time "$t_kill" || fail "checks"
log "PASS: $(python3 -c "print(f'{$(date +%s.%N) - $t0:.0f}')") s"
keep=0
