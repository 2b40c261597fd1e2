#!/usr/bin/env bash
# Hostile DDS input against the real services (tests/services/hostile/hostile_input.cpp has
# the cases): profile-store and fleet-solver on a unique loopback domain with small limits
# (so that the caps are reached quickly), the hostile participant, then a clean shutdown.
# Usage: run_hostile.sh --fleetctl F --solver S --store P --hostile H --source-dir DIR [--keep]
source "$(dirname "$0")/../../harness.sh"
harness_init hostile 71 "fleetctl solver store hostile" "" "$@"
harness_log_lines=20
echo "domain $ROADFLEET_DDS_DOMAIN, work dir $work"
"$fleetctl" simulate --out "$work/sc" --config "$src/tests/services/e2e/small_scenario.yaml" > "$work/simulate.log" 2>&1
pass=$(ls "$work"/sc/passes/*.csv | head -n 1)

# Small limits, so that the caps are reached with a handful of samples.
cat > "$work/fleet-solver.yaml" <<YAML
dds_config: $src/config/dds/dds.yaml
log_level: info
health_period_s: 0.5
fleet_solver:
  service_id: solver-under-attack
  roads: $work/sc/roads.geojson
  pipeline_config: $src/config/pipeline.yaml
  state_db: $work/solver.sqlite
  debounce_s: 1.0
  chunk_timeout_s: 3
  max_chunk_samples: 100000
  max_partial_passes: 8
  max_partial_passes_per_vehicle: 2
  max_pending_resolves: 4
YAML
cat > "$work/profile-store.yaml" <<YAML
dds_config: $src/config/dds/dds.yaml
log_level: info
health_period_s: 0.5
profile_store:
  service_id: store-under-attack
  db_path: $work/store.sqlite
  roads: $work/sc/roads.geojson
  max_reply_bytes: 100000
YAML

"$store" --config "$work/profile-store.yaml" > "$work/store.log" 2>&1 &
store_pid=$!; pids+=("$store_pid")
"$solver" --config "$work/fleet-solver.yaml" > "$work/solver.log" 2>&1 &
solver_pid=$!; pids+=("$solver_pid")

rc=0
"$hostile" --dds "$src/config/dds/dds.yaml" --pass "$pass" --roads "$work/sc/roads.geojson" \
  --solver-id solver-under-attack --store-id store-under-attack --chunk-timeout-s 3 \
  --max-partial-passes 8 --max-partial-per-vehicle 2 --rss-bound-mb "${ROADFLEET_HOSTILE_RSS_BOUND_MB:-64}" \
  | tee "$work/hostile.txt" || rc=$?
[[ $rc == 0 ]] || fail "hostile_input exited with $rc"
kill -0 "$solver_pid" 2>/dev/null || fail "fleet-solver died"
kill -0 "$store_pid" 2>/dev/null || fail "profile-store died"
echo "log lines naming the rejections: fleet-solver $(grep -c 'rejected\|refused\|dropped' "$work/solver.log"), profile-store $(grep -c 'rejected\|bad request' "$work/store.log")"
stop "$solver_pid" fleet-solver
stop "$store_pid" profile-store
pids=()
keep=0
echo "PASS"
