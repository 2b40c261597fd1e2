#!/usr/bin/env bash
# A corrupt SQLite file at start (issue 9): each service (profile-store, fleet-solver,
# vehicle-agent) given (a) a file that is not a database and (b) a database whose pages
# are damaged must exit 1 (service_main.h: runtime failure) with an error naming the
# file, and leave the file as it was (nothing overwritten).
domain_salt=173
source "$(dirname "$0")/lib.sh"
log "domain $ROADFLEET_DDS_DOMAIN, work dir $work"
write_configs
simulate "$src/tests/services/e2e/small_scenario.yaml"
# Real files of each service to damage: run each once and stop it cleanly.
start_store; sleep 2
start_solver; sleep 2
start_agent veh-01 "$work/sc/passes"
wait_until 30 "veh-01's pass spooled" grep -q "spooled" "$work/agent-veh-01.log"
wait_until 60 "the solver storing veh-01's pass" grep -q "accepted" "$work/solver.log"
for n in veh-01 solver store; do stop "$n"; done

run_expect_failure() {  # run_expect_failure CASE FILE PATTERN -- COMMAND...
  local case=$1 file=$2 pattern=$3; shift 4
  local before rc=0
  before=$(sha256sum "$file")
  timeout 60 "$@" > "$work/$case.out" 2>&1 || rc=$?
  [[ $rc == 1 ]] || fail "$case: exit $rc, expected 1: $(tail -n 3 "$work/$case.out")"
  grep -q "$file" "$work/$case.out" || fail "$case: the error does not name $file: $(tail -n 3 "$work/$case.out")"
  grep -q "$pattern" "$work/$case.out" || fail "$case: no '$pattern' in: $(tail -n 3 "$work/$case.out")"
  [[ $(sha256sum "$file") == "$before" ]] || fail "$case: $file was changed"
  echo "  $case: exit 1: $(grep "\[error\]" "$work/$case.out" | head -n 1 | cut -c27-220)"
}
damage() {  # damage FILE: 4 KiB of seeded garbage over the second page (header and schema page intact)
  python3 - "$1" <<'PY'
import random, sys
random.seed(1)
with open(sys.argv[1], "r+b") as f:
    f.seek(4096)
    f.write(bytes(random.getrandbits(8) for _ in range(4096)))
PY
}
garbage() { head -c 65536 /dev/urandom > "$1"; }
for kind in garbage damaged; do
  mkdir -p "$work/$kind"
  cp "$work/store.sqlite" "$work/$kind/store.sqlite"
  cp "$work/solver.sqlite" "$work/$kind/solver.sqlite"
  cp "$work/agent-veh-01.sqlite" "$work/$kind/spool.sqlite"
  for f in store solver spool; do
    if [[ $kind == garbage ]]; then garbage "$work/$kind/$f.sqlite"; else damage "$work/$kind/$f.sqlite"; fi
  done
  pattern=$([[ $kind == garbage ]] && echo "not a" || echo "damaged")
  run_expect_failure "store-$kind" "$work/$kind/store.sqlite" "$pattern" -- \
    "$store" --config "$work/store.yaml" --db "$work/$kind/store.sqlite"
  run_expect_failure "solver-$kind" "$work/$kind/solver.sqlite" "$pattern" -- \
    "$solver" --config "$work/solver.yaml" --roads "$work/sc/roads.geojson" --state "$work/$kind/solver.sqlite"
  run_expect_failure "agent-$kind" "$work/$kind/spool.sqlite" "$pattern" -- \
    "$agent" --config "$work/agent.yaml" --vehicle-id veh-01 --source "$work/sc/passes" --spool "$work/$kind/spool.sqlite"
done
log "PASS: 6 corrupt files refused at start with exit 1"
keep=0
