#!/usr/bin/env bash
# Revisions survive a lost solver database (issue 9). The first pass of each of the 4
# vehicles is solved and stored; the fleet-solver is SIGKILLed, its state DB deleted, and
# it is restarted empty; the second passes follow. The store must take the new solves:
# every fully covered section gets a revision above the one it had (without the fix the
# solver restarts at revision 1 and the store ignores it as stale).
domain_salt=113
source "$(dirname "$0")/lib.sh"
log "domain $ROADFLEET_DDS_DOMAIN, work dir $work"
write_configs
simulate "$here/faults_scenario.yaml"
# The passes in time order per vehicle: first -> batch1, second -> batch2.
mkdir -p "$work/batch1" "$work/batch2"
for v in veh-01 veh-02 veh-03 veh-04; do
  files=($(ls "$work/sc/passes/${v}_"*.csv | sort))
  cp "${files[0]}" "$work/batch1/"; cp "${files[1]}" "$work/batch2/"
done
inner=(R1/fwd/1 R1/fwd/2 R1/fwd/3)
store_revisions() {  # section -> latest revision and passes, from the store file
  python3 - "$work/store.sqlite" <<'PY'
import sqlite3, sys
db = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True)
for sid, rev, n in db.execute("SELECT s.section_id, s.latest_revision, r.n_passes FROM sections s JOIN section_revisions r "
                              "ON r.section_id = s.section_id AND r.revision = s.latest_revision ORDER BY 1"):
    print(sid, rev, n)
PY
}
inner_have() {  # inner_have MIN_REVISION_FILE|- PASSES: every inner section above the old revision with >= PASSES passes
  store_revisions > "$work/revisions.txt" 2>/dev/null || return 1
  python3 - "$work/revisions.txt" "$1" "$2" "${inner[@]}" <<'PY'
import sys
now = {l.split()[0]: (int(l.split()[1]), int(l.split()[2])) for l in open(sys.argv[1])}
old = {} if sys.argv[2] == "-" else {l.split()[0]: int(l.split()[1]) for l in open(sys.argv[2])}
ok = all(s in now and now[s][0] > old.get(s, 0) and now[s][1] >= int(sys.argv[3]) for s in sys.argv[4:])
sys.exit(0 if ok else 1)
PY
}
start_store
start_solver
for v in veh-01 veh-02 veh-03 veh-04; do start_agent "$v" "$work/batch1"; done
wait_until 150 "the first passes solved and stored" inner_have - 4
sleep 3  # let the last solves of the first batch settle
store_revisions > "$work/before.txt"
log "before: $(tr '\n' ';' < "$work/before.txt")"
kill9 solver
rm -f "$work/solver.sqlite" "$work/solver.sqlite-wal" "$work/solver.sqlite-shm"
log "solver SIGKILLed, its state DB deleted; restarting it empty"
start_solver
for v in veh-01 veh-02 veh-03 veh-04; do stop "$v"; start_agent "$v" "$work/batch2"; done
# The new solver knows only the new passes: each inner section solved again (>= 3 vehicles).
wait_until 240 "new revisions above the old ones in the store" inner_have "$work/before.txt" 3
store_revisions > "$work/after.txt"
log "after: $(tr '\n' ';' < "$work/after.txt")"
grep -q "learned from fleet/section_profiles" "$work/solver.log" || fail "the solver did not learn revisions from the store"
learned=$(grep -c "learned from fleet/section_profiles" "$work/solver.log")
conflicts=$(grep -c "solving again" "$work/solver.log" || true)
for v in veh-01 veh-02 veh-03 veh-04; do stop "$v"; done
stop solver
stop store
python3 "$here/check_state.py" "$work" --lost-db > "$work/check.txt" || { cat "$work/check.txt"; fail "state checks"; }
grep integrity "$work/check.txt"
log "PASS: $learned revisions learned from the store, $conflicts sections solved again after a stale revision"
keep=0
