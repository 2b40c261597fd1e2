#!/usr/bin/env bash
# Read-only and full database directories (issue 9), on small tmpfs mounts (needs root
# and mount(2); otherwise reports skip, exit 77).
#  1. A read-only directory at start: each service exits 1 naming its file, for a new
#     file and for an existing one.
#  2. A full disk while running: the fleet-solver's state directory (tmpfs 160 KiB, a pass
#     is ~250 KB stored) refuses the passes: none is acked (the agents keep them), none rejected,
#     fleet/health says "degraded" with storage_errors. The profile-store's directory
#     (tmpfs 256 KiB) fills once the solver can store: it keeps the refused profiles in
#     memory, "degraded" with unstored > 0. Each mount is then grown: every pass is
#     accepted, every profile stored, both back to "running"; nothing lost.
domain_salt=199
source "$(dirname "$0")/lib.sh"
mkdir -p "$work/probe"
if ! mount -t tmpfs -o size=64k tmpfs "$work/probe" 2> "$work/mount.err"; then
  echo "SKIP: cannot mount a tmpfs here ($(cat "$work/mount.err")); read-only and full disks are not simulated"
  keep=0; exit 77
fi
umount "$work/probe"
log "domain $ROADFLEET_DDS_DOMAIN, work dir $work"
simulate "$src/tests/services/e2e/small_scenario.yaml"
mnt() {  # mnt DIR OPTIONS
  mkdir -p "$1"; mount -t tmpfs -o "$2" tmpfs "$1" || fail "mount $1"; mounts+=("$1")
}

# 1. Read-only directory.
write_configs
mnt "$work/ro" size=4m
start_store --db "$work/ro/existing-store.sqlite"; sleep 2; stop store
start_solver --state "$work/ro/existing-solver.sqlite"; sleep 2; stop solver
mount -o remount,ro "$work/ro" || fail "remount read-only"
expect_exit1() {  # expect_exit1 CASE FILE -- COMMAND...
  local case=$1 file=$2 rc=0; shift 3
  timeout 60 "$@" > "$work/$case.out" 2>&1 || rc=$?
  [[ $rc == 1 ]] || fail "$case: exit $rc, expected 1: $(tail -n 3 "$work/$case.out")"
  grep -q "$file" "$work/$case.out" || fail "$case: the error does not name $file: $(tail -n 3 "$work/$case.out")"
  echo "  $case: exit 1: $(grep "\[error\]" "$work/$case.out" | head -n 1 | cut -c27-220)"
}
for f in new existing; do
  expect_exit1 "store-ro-$f" "$work/ro/$f-store.sqlite" -- "$store" --config "$work/store.yaml" --db "$work/ro/$f-store.sqlite"
  expect_exit1 "solver-ro-$f" "$work/ro/$f-solver.sqlite" -- "$solver" --config "$work/solver.yaml" \
    --roads "$work/sc/roads.geojson" --state "$work/ro/$f-solver.sqlite"
done
expect_exit1 "agent-ro-new" "$work/ro/spool.sqlite" -- "$agent" --config "$work/agent.yaml" --vehicle-id veh-01 \
  --source "$work/sc/passes" --spool "$work/ro/spool.sqlite"

# 2. Full disks while running.
mnt "$work/full-solver" size=160k
mnt "$work/full-store" size=256k
sed -i "s|$work/store.sqlite|$work/full-store/store.sqlite|" "$work/store.yaml"
sed -i "s|$work/solver.sqlite|$work/full-solver/solver.sqlite|" "$work/solver.yaml"
start_store
start_solver
for v in veh-01 veh-02 veh-03 veh-04; do start_agent "$v" "$work/sc/passes" --exit-when-done; done
wait_until 60 "the solver degraded with storage errors" health_is \
  's["fleet-solver-1"]["state"] == "degraded" and c("fleet-solver-1", "storage_errors") >= 2'
sleep 5
python3 - "$work"/agent-veh-0?.sqlite <<'PY' || fail "a pass was acked while the solver's disk was full"
import sqlite3, sys
states = [r[0] for f in sys.argv[1:] for r in sqlite3.connect(f"file:{f}?mode=ro", uri=True).execute("SELECT state FROM spool")]
print(f"  solver disk full: spools {dict((s, states.count(s)) for s in set(states))}")
sys.exit(0 if states.count("pending") == 4 else 1)
PY
errors=$(python3 -c 'import json,sys; print([x for x in json.load(open(sys.argv[1])) if x["service_id"]=="fleet-solver-1"][0]["counters"]["storage_errors"])' "$work/status.json")
log "solver degraded, $errors storage errors, every pass still pending in the spools; growing its disk"
mount -o remount,size=64m "$work/full-solver" || fail "remount"
wait_until 90 "the store degraded with unstored profiles" health_is \
  's["profile-store-1"]["state"] == "degraded" and c("profile-store-1", "unstored") >= 1'
cp "$work/status.json" "$work/status-store-full.json"
store_figures=$(python3 - "$work/status-store-full.json" <<'PY'
import json, sys
c = [x for x in json.load(open(sys.argv[1])) if x["service_id"] == "profile-store-1"][0]["counters"]
print("unstored %g, storage_errors %g, profiles_stored %g" % (c["unstored"], c["storage_errors"], c["profiles_stored"]))
PY
)
log "store degraded: $store_figures; growing its disk"
mount -o remount,size=64m "$work/full-store" || fail "remount"
for v in veh-01 veh-02 veh-03 veh-04; do
  wait_exit "$v"; [[ $rc == 0 ]] || fail "agent $v exited with $rc"
done
wait_until 60 "both back to running, nothing unstored" health_is \
  's["profile-store-1"]["state"] == "running" and c("profile-store-1", "unstored") == 0 and s["fleet-solver-1"]["state"] == "running"'
stop solver
stop store
for f in solver store; do ln -sf "$work/full-$f/$f.sqlite" "$work/$f.sqlite"; done
python3 "$here/check_state.py" "$work" --inner R1/fwd/1,R1/fwd/2,R1/fwd/3 > "$work/check.txt" || { cat "$work/check.txt"; fail "state checks"; }
cat "$work/check.txt"
log "PASS: read-only directories refused at start (5 cases, exit 1); full disks: degraded, nothing acked or lost, all delivered after"
keep=0
