#!/usr/bin/env bash
# Service-path benchmark on this machine (loopback, UDP loopback profile, own DDS domain):
#   - ingest: one vehicle-agent replays every pass of a simulated campaign (fleet-pass/1
#     directory) to a fleet-solver; passes/s from the solver's first to last accept, and
#     the agent's wall time (start -> everything acked, incl. DDS discovery);
#   - solve: passes and sections per second of solver CPU (solve_seconds_total);
#   - end-to-end latency: the agent's last publish -> every section queryable in the
#     profile store with all its passes (fleetctl sections --json, polled every 0.2 s);
#   - raw Fast DDS throughput of the same payload (transport_bench, same pass size) for
#     comparison.
# Usage: tools/bench/service_path.sh [BUILD_DIR] [SCENARIO_YAML]
#   default build dir build/ (or $ROADFLEET_BUILD_DIR), scenario config/scenario/demo.yaml.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-${ROADFLEET_BUILD_DIR:-$root/build}}
scenario=${2:-$root/config/scenario/demo.yaml}
fleetctl=$build/tools/fleetctl/fleetctl
work=$(mktemp -d /tmp/rf_bench.XXXXXX)
export ROADFLEET_DDS_DOMAIN=$(( ($$ + 57) % 230 ))
pids=()
trap 'for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; rm -rf "$work"' EXIT
ts() { date +%s.%N; }
log_time() {  # spdlog "[YYYY-mm-dd HH:MM:SS.mmm]" of a line -> epoch seconds
  date -d "$(sed -E 's/^\[([^]]+)\].*/\1/' <<< "$1")" +%s.%N
}

"$fleetctl" simulate --out "$work/sc" --config "$scenario" > "$work/simulate.log" 2>&1
n_passes=$(ls "$work/sc/passes" | wc -l)
bytes=$(du -cb "$work/sc/passes"/*.csv | tail -n 1 | cut -f1)
samples=$(( $(cat "$work/sc/passes"/*.csv | grep -vc '^#\|^t_s') / n_passes ))
rate=$(grep -m1 sample_rate_hz "$scenario" | sed 's/.*: *//; s/ .*//')
echo "campaign: $n_passes passes, $samples samples each on average at $rate Hz, $((bytes / 1024)) KiB of CSV"

"$build/services/profile-store/profile-store" --config "$root/config/services/profile-store.yaml" \
  --db "$work/store.sqlite" > "$work/store.log" 2>&1 &
pids+=($!)
"$build/services/fleet-solver/fleet-solver" --config "$root/config/services/fleet-solver.yaml" \
  --roads "$work/sc/roads.geojson" --state "$work/solver.sqlite" > "$work/solver.log" 2>&1 &
pids+=($!)
sleep 1
t_agent=$(ts)
"$build/services/vehicle-agent/vehicle-agent" --config "$root/config/services/vehicle-agent.yaml" --all-vehicles \
  --source "$work/sc/passes" --spool "$work/agent.sqlite" --exit-when-done > "$work/agent.log" 2>&1
t_acked=$(ts)
last_pub=$(log_time "$(grep ' published (' "$work/agent.log" | tail -n 1)")
first_acc=$(log_time "$(grep ' accepted (' "$work/solver.log" | head -n 1)")
last_acc=$(log_time "$(grep ' accepted (' "$work/solver.log" | tail -n 1)")

# Latency: every section with data stored with its final pass count (as the solver's
# offline twin would count them): wait until the store's counts stop changing and the
# solver queue is empty.
expected=$("$fleetctl" solve --roads "$work/sc/roads.geojson" --passes "$work/sc/passes" --out "$work/offline" \
  --config "$root/config/pipeline.yaml" 2>/dev/null | grep -c '^R' || true)
while :; do
  now=$(ts)
  if "$fleetctl" sections --json --timeout 2 > "$work/sections.json" 2>/dev/null; then
    got=$(grep -c '"section_id"' "$work/sections.json" || true)
    [[ $got -ge $expected ]] && { t_queryable=$now; break; }
  fi
  (( SECONDS > ${ROADFLEET_BENCH_TIMEOUT_S:-300} )) && { echo "timeout waiting for $expected sections"; tail -n 5 "$work/solver.log"; exit 1; }
  sleep 0.2
done
sleep 2.5  # let the solver's health catch up
status=$("$fleetctl" status --json --timeout 3)
solve_s=$(grep -o '"solve_seconds_total": *[0-9.e+-]*' <<< "$status" | head -n 1 | sed 's/.*: *//')
solved=$(grep -o '"sections_solved": *[0-9.]*' <<< "$status" | head -n 1 | sed 's/.*: *//')

awk -v n="$n_passes" -v a0="$t_agent" -v a1="$t_acked" -v f="$first_acc" -v l="$last_acc" -v p="$last_pub" \
    -v q="$t_queryable" -v s="$solve_s" -v k="$solved" -v e="$expected" 'BEGIN {
  printf "ingest:  %d passes accepted in %.2f s (first -> last accept): %.1f passes/s; agent start -> all acked %.2f s\n",
         n, l - f, (l > f ? (n - 1) / (l - f) : 0), a1 - a0;
  printf "solve:   %d section solves in %.2f s of solver time: %.2f sections/s, %.2f passes/s\n",
         k, s, (s > 0 ? k / s : 0), (s > 0 ? n / s : 0);
  printf "latency: last pass published -> all %d sections queryable in the store: %.2f s\n", e, q - p;
}'
duration=$(awk -v n="$samples" -v r="$rate" 'BEGIN { printf "%.3f", n / r }')
echo "raw Fast DDS (transport_bench, same payload: $duration s at $rate Hz, UDP loopback):"
"$build/libs/transport/transport_bench" --seconds "$duration" --rate "$rate" --count 100 --profile udp 2>&1 | sed 's/^/  /'
