# Shared by the fault tests (sourced): arguments, a private DDS domain, a work dir,
# service configs written there, start/stop helpers and log-based waits.
#   --fleetctl --solver --agent --store EXE   --source-dir REPO
source "$(dirname "${BASH_SOURCE[0]}")/../../harness.sh"
harness_init faults "${domain_salt:-57}" "fleetctl solver agent store" "" "$@"
harness_log_lines=12
here=$src/tests/services/faults
declare -A pid_of=()
mounts=()
cleanup() {  # the harness's cleanup for processes by name and the test mounts
  for n in "${!pid_of[@]}"; do kill -KILL "${pid_of[$n]}" 2>/dev/null || true; done
  for n in "${!pid_of[@]}"; do wait "${pid_of[$n]}" 2>/dev/null || true; done
  for m in "${mounts[@]}"; do umount "$m" 2>/dev/null || umount -l "$m" 2>/dev/null || true; done
  if [[ $keep == 0 && $keep_always == 0 ]]; then rm -rf "$work"; else echo "logs kept in $work"; fi
  release_dds_domain
}
trap cleanup EXIT
log() { echo "[$(date +%H:%M:%S)] $*"; }

# Service YAMLs in the work dir: short resend interval, chunked passes (a kill mid-pass
# leaves a partial pass), the repository's DDS config and pipeline.
write_configs() {  # write_configs [spool_limit_mb]
  cat > "$work/store.yaml" <<Y
dds_config: $src/config/dds/dds.yaml
log_level: info
health_period_s: 1
profile_store:
  service_id: profile-store-1
  db_path: $work/store.sqlite
Y
  cat > "$work/solver.yaml" <<Y
dds_config: $src/config/dds/dds.yaml
log_level: info
health_period_s: 1
fleet_solver:
  service_id: fleet-solver-1
  pipeline_config: $src/config/pipeline.yaml
  state_db: $work/solver.sqlite
  debounce_s: 2.0
  chunk_timeout_s: 30
  revision_sync_s: 3
Y
  cat > "$work/agent.yaml" <<Y
dds_config: $src/config/dds/dds.yaml
log_level: info
health_period_s: 1
vehicle_agent:
  service_id: vehicle-agent-{vehicle_id}
  max_chunk_samples: 8000
  resend_interval_s: 10
  spool_limit_mb: ${1:-0}
Y
}

simulate() {  # simulate SCENARIO -> $work/sc (roads.geojson, passes/, truth/)
  "$fleetctl" simulate --out "$work/sc" --config "$1" > "$work/simulate.log" 2>&1 || fail "fleetctl simulate"
}

# start NAME LOG -- COMMAND...: runs in the background, pid in pid_of[NAME]; output appended to LOG.
start() {
  local name=$1 logf=$2; shift 3
  echo "---- start $(date +%H:%M:%S.%N)" >> "$logf"
  "$@" >> "$logf" 2>&1 &
  pid_of[$name]=$!
}
start_store() { start store "$work/store.log" -- "$store" --config "$work/store.yaml" "$@"; }
start_solver() { start solver "$work/solver.log" -- "$solver" --config "$work/solver.yaml" --roads "$work/sc/roads.geojson" "$@"; }
start_agent() {  # start_agent VEHICLE SOURCE [args]
  local v=$1 s=$2; shift 2
  start "$v" "$work/agent-$v.log" -- "$agent" --config "$work/agent.yaml" --vehicle-id "$v" --source "$s" \
    --spool "$work/agent-$v.sqlite" "$@"
}
kill9() {  # kill9 NAME: SIGKILL and reap
  local p=${pid_of[$1]:-}
  [[ -n $p ]] || return 0
  kill -KILL "$p" 2>/dev/null || true
  wait "$p" 2>/dev/null || true
  unset "pid_of[$1]"
}
stop() {  # stop NAME: SIGTERM, require exit 0
  local p=${pid_of[$1]:-} rc=0
  [[ -n $p ]] || return 0
  kill -TERM "$p" 2>/dev/null || true
  wait "$p" || rc=$?
  unset "pid_of[$1]"
  [[ $rc == 0 ]] || fail "$1 exited with $rc after SIGTERM"
}
wait_exit() {  # wait_exit NAME: wait for the process; its exit code in $rc
  local p=${pid_of[$1]:-}
  rc=0
  wait "$p" || rc=$?
  unset "pid_of[$1]"
}
wait_until() {  # wait_until SECONDS DESCRIPTION COMMAND...: poll every 0.5 s
  local secs=$1 what=$2; shift 2
  for _ in $(seq 1 $(( secs * 2 ))); do "$@" > /dev/null 2>&1 && return 0; sleep 0.5; done
  fail "$what not within $secs s"
}
# status_timeout_s: how long a snapshot listens (a new participant must discover the services
# first: under a parallel ctest's load that took longer than 2 s, seen in CI 2026-12-21 #10).
status_json() { "$fleetctl" status --json --timeout "${status_timeout_s:-2}" 2> /dev/null; }
# health FIELD-EXPR: python expression over `s` (services by id) from fleetctl status --json
health_is() {
  status_json > "$work/status.json" || return 1
  python3 - "$work/status.json" "$1" <<'PY'
import json, sys
s = {x["service_id"]: x for x in json.load(open(sys.argv[1]))}
c = lambda sid, name: s[sid]["counters"].get(name, 0) if sid in s else None
sys.exit(0 if eval(sys.argv[2]) else 1)
PY
}
