#!/usr/bin/env bash
# Scale-out on DDS (issue 10, docs/decisions.md D26): three fleet-solvers (share_by section)
# and two profile-stores on loopback, 4 vehicle-agents (scaleout_scenario.yaml: 12 passes,
# sent in two waves). Mid-way through the second wave fleet-solver-2 and profile-store-1
# are SIGKILLed. Checks (check_scaleout.py): every pass accepted in its spool and acked by
# exactly one solver ("ack written" lines over all solver logs); no section published twice
# from the same pass set (the pass-set digest in the solve log lines) nor under one revision
# twice; the surviving store's sections equal the offline `fleetctl solve` of the same
# passes (same sections and pass counts; with known vehicles the same IRI to the 6 digits
# the offline CSV prints and the same elevations within 1e-11 m, else IRI within
# SCALEOUT_IRI_TOL, default 0.05 relative); both stores answered queries while both were
# alive; the killed store, restarted, catches up with the latest revision of every section.
# Prints the figures.
domain_salt=89
source "$(dirname "$0")/../faults/lib.sh"
status_timeout_s=5  # five services and four agents to discover per snapshot, beside other tests
here_so=$src/tests/services/scaleout
# Known vehicles (default): every section takes the calibrated fast path, whose result does
# not depend on which solver solves what when, so the service must equal the offline solve.
# SCALEOUT_KNOWN=0: the vehicles are calibrated by the consensus as passes arrive (the result
# then depends on what was solved before what, also with one solver). SCALEOUT_SINGLE=1: one
# solver and one store, no kills (the single-instance service, for comparison).
known=${SCALEOUT_KNOWN:-1}
single=${SCALEOUT_SINGLE:-0}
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
$([[ $known == 1 ]] && echo "  vehicles: $work/sc/truth/vehicles.yaml")
Y
done
simulate "$here_so/scaleout_scenario.yaml"
# Wave 1: each vehicle's earliest pass; wave 2: all of them (the spools skip what was acked).
mkdir -p "$work/wave1"
for v in veh-01 veh-02 veh-03 veh-04; do
  f=$(grep -l "^# vehicle_id=$v\$" "$work"/sc/passes/*.csv | while read -r p; do
        echo "$(grep -m1 '^# start_utc=' "$p")|$p"; done | sort | head -1 | cut -d'|' -f2)
  cp "$f" "$work/wave1/"
done
log "$(ls "$work"/sc/passes | wc -l) passes, wave 1: $(ls "$work"/wave1 | wc -l)"

start_store_i() { start "store-$1" "$work/store-$1.log" -- "$store" --config "$work/store-$1.yaml"; }
start_solver_i() {
  start "solver-$1" "$work/solver-$1.log" -- "$solver" --config "$work/solver-$1.yaml" --roads "$work/sc/roads.geojson"
}
if [[ $single == 1 ]]; then solvers=(1) stores=(1); else solvers=(1 2 3) stores=(1 2); fi
t0=$(date +%s.%N)
for i in "${stores[@]}"; do start_store_i "$i"; done
for i in "${solvers[@]}"; do start_solver_i "$i"; done
ns=${#solvers[@]} nst=${#stores[@]}
wait_until 60 "$ns solver(s) and $nst store(s) seeing each other" health_is \
  "all(c(f'fleet-solver-{i}', 'share_members') == $ns for i in range(1, $ns + 1)) and all(c(f'profile-store-{i}', 'share_members') == $nst for i in range(1, $nst + 1))"
log "$ns solver(s) and $nst store(s) see each other"

# A wave: one agent per vehicle. It is stopped once every pass of its source is accepted in
# its spool and every solver's reader matched it (a solver that matches after a pass was
# acked gets it from the agent's transient-local history, D26; a vehicle that leaves before
# that leaves its passes with the solvers that had matched).
run_wave() { for v in veh-01 veh-02 veh-03 veh-04; do start_agent "$v" "$1"; done; }
wave_done() {  # wave_done SOURCE
  python3 - "$work" "$1" <<'PY' || return 1
import glob, os, sqlite3, sys
W, src = sys.argv[1], sys.argv[2]
for f in glob.glob(os.path.join(src, "*.csv")):
    h = dict(l[1:].strip().split("=", 1) for l in open(f) if l.startswith("#") and "=" in l)
    db = sqlite3.connect(f"file:{W}/agent-{h['vehicle_id']}.sqlite?mode=ro", uri=True)
    r = db.execute("SELECT state FROM spool WHERE pass_id = ?", (f"{h['vehicle_id']}@{h['start_utc']}",)).fetchone()
    if not r or r[0] != "accepted":
        sys.exit(1)
PY
  for v in veh-01 veh-02 veh-03 veh-04; do
    grep -q "$ns reader(s) of fleet/passes matched" <(sed -n '/---- start/h; //!H; ${x;p}' "$work/agent-$v.log") || return 1
  done
}
stop_agents() { for v in veh-01 veh-02 veh-03 veh-04; do stop "$v"; done; }
run_wave "$work/wave1"
wait_until 60 "wave 1 accepted and seen by every solver" wave_done "$work/wave1"
stop_agents
log "wave 1 acked"
wait_until 90 "a first profile in the stores" bash -c "'$fleetctl' sections --json --timeout 3 | grep -q section_id"
# Both stores share the queries: ask a few times; each leaves some to the other.
for _ in $(seq 1 8); do "$fleetctl" sections --json --timeout 5 > /dev/null || fail "fleetctl sections"; done
if [[ $single == 0 ]]; then
  # A status snapshot can miss a store whose health sample is late: read it again a few times.
  # Each query goes to one store by its hash, so 8 of them all land on one store about once
  # in 128 runs (seen in CI, 2026-12-21): each retry asks once more as well.
  shared() { health_is "all((c(f'profile-store-{i}', 'queries_left_to_others') or 0) > 0 for i in (1, 2))"; }
  for _ in $(seq 1 10); do
    shared && break
    "$fleetctl" sections --json --timeout 5 > /dev/null || fail "fleetctl sections"
    sleep 1
  done
  shared || fail "the two stores did not share the queries: $(cat "$work/status.json")"
fi
log "queries shared: $(python3 -c "import json; s={x['service_id']: x['counters'] for x in json.load(open('$work/status.json'))}; print(', '.join(f'{k} left {int(v[\"queries_left_to_others\"])}' for k, v in sorted(s.items()) if k.startswith('profile-store')))")"

log "wave 2"
run_wave "$work/sc/passes"
# mid-campaign: once every agent has matched every solver, its passes on their way
wait_until 30 "wave-2 agents matching every solver" bash -c \
  "for v in veh-01 veh-02 veh-03 veh-04; do sed -n '/---- start/h; //!H; \${x;p}' '$work'/agent-\$v.log | grep -q '$ns reader(s) of fleet/passes matched' || exit 1; done"
sleep 0.5
t_kill=$(date +%s.%N)
if [[ $single == 0 ]]; then
  log "SIGKILL fleet-solver-2 and profile-store-1"
  kill9 solver-2
  kill9 store-1
fi
wait_until 120 "wave 2 accepted" wave_done "$work/sc/passes"
log "wave 2 acked, $(python3 -c "print(f'{$(date +%s.%N) - $t_kill:.1f}')") s after the kills"
stop_agents
# Settled: the two solvers idle twice in a row, a debounce apart.
idle() { health_is "all(c(f'fleet-solver-{i}', 'queue_length') == 0 for i in ($([[ $single == 1 ]] && echo 1, || echo 1, 3)))"; }
wait_until 120 "the surviving solvers idle" idle
sleep 3
wait_until 120 "the surviving solvers idle (again)" idle
t_settled=$(date +%s.%N)
log "settled $(python3 -c "print(f'{$t_settled - $t_kill:.1f}')") s after the kills"
"$fleetctl" sections --json --timeout 10 > "$work/sections.json" || fail "fleetctl sections"
# The killed store, restarted, catches up from the transient-local state.
if [[ $single == 0 ]]; then
  start_store_i 1
  wait_until 60 "profile-store-1 back" health_is "c('profile-store-1', 'share_members') == 2"
  sleep 4
fi
"$fleetctl" solve --roads "$work/sc/roads.geojson" --passes "$work/sc/passes" --out "$work/ref" --config "$src/config/pipeline.yaml" \
  $([[ $known == 1 ]] && echo --vehicles "$work/sc/truth/vehicles.yaml") --no-progress > "$work/ref_solve.log" 2>&1 ||
  fail "fleetctl solve"
for n in "${!pid_of[@]}"; do [[ $n == solver-* || $n == store-* ]] && stop "$n"; done
python3 "$here_so/check_scaleout.py" "$work" --tol "$tol" $([[ $known == 1 ]] && echo --exact) --kill-time "$t_kill" ||
  fail "checks"
log "PASS: $(python3 -c "print(f'{$(date +%s.%N) - $t0:.0f}')") s"
keep=0
