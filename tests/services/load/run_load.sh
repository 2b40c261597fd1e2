#!/usr/bin/env bash
# Load test: the real profile-store and fleet-solver on a unique loopback domain, N simulated
# vehicles (a campaign of `fleetctl simulate`) in P agent processes (load_agents) releasing
# passes at R passes/s in total for T s. Samples every 10 s: VmRSS of every process and the
# solver's passes_accepted / queue_length (fleetctl status). Checks
#  1. zero loss: every released pass acked accepted exactly once (each agent's RESULT) and
#     stored in the solver's state DB (accepted rows = released);
#  2. rate held: accepted passes/s over the release window >= 90 % of R, and the solver's
#     queue at the end of it no longer than R x 10 s;
#  3. memory flat once steady: steady is from max(T/3, N/R + 10 s) on (every vehicle has
#     driven once, so per-vehicle state - calibrations, their DDS instances - is complete,
#     and every section has more passes than the fleet-solver's max_section_passes, so its
#     solves no longer grow); from there to the end of the release the
#     VmRSS of the profile-store and each agent, and the fleet-solver's heap in use between
#     solves (health counter heap_between_solves_mib), grow by <= 16 MiB, small against the
#     pass data arriving meanwhile (printed: 16 bytes per sample, acceleration and pitch
#     rate; ~47 MiB in the default run). The solver keeps no pass data in memory (D24). Its
#     VmRSS is printed, not checked: glibc keeps each solve thread's freed peak (a 32-pass
#     consensus works in ~90 MiB), so it steps up whenever two solves first peak together,
#     at any time of a run (CI: +24 MiB at t = 168 s of 240, with a flat heap).
# Usage: run_load.sh --fleetctl F --solver S --store P --agents A --source-dir DIR
#          [--vehicles 100] [--processes 4] [--rate 1] [--duration-s 240] [--keep]
vehicles=100 processes=4 rate=1 duration=240
source "$(dirname "$0")/../../harness.sh"
harness_init load 113 "fleetctl solver store agents" "vehicles processes rate duration-s=duration" "$@"
rss() { awk '/^VmRSS:/ { printf "%.1f", $2 / 1024 }' "/proc/$1/status" 2>/dev/null || echo -1; }

# The fleet: N half-cars, one pass each over a 300 m road (3 sections), 500 Hz, 1 Hz GPS.
cat > "$work/scenario.yaml" <<YAML
scenario:
  road_id: R1
  road_length_m: 300
  turn_deg: 20
  section_length_m: 100
  road_class: B
  model: half_car
  vehicles: $vehicles
  passes_per_vehicle: 1
  parameter_spread: 0.10
  speed_min_mps: 12
  speed_max_mps: 20
  sample_rate_hz: 500
  gps_rate_hz: 1
  gps_error_m: 3
  snr_power_ratio: 100
  max_start_offset_m: 10
  seed: 2027
YAML
echo "domain $ROADFLEET_DDS_DOMAIN, work dir $work; $vehicles vehicles in $processes processes, $rate passes/s for $duration s"
# libs/scenario starts each vehicle's pass later in the day and writes hour 24 past ~96
# vehicles: the fleet is simulated in batches of <= 50 (other seeds, vehicle ids prefixed).
batch=0 left=$vehicles
while (( left > 0 )); do
  n=$(( left < 50 ? left : 50 ))
  sed -e "s/vehicles: $vehicles/vehicles: $n/" -e "s/seed: 2027/seed: $((2027 + batch))/" "$work/scenario.yaml" \
    > "$work/scenario-$batch.yaml"
  "$fleetctl" simulate --out "$work/sc-$batch" --config "$work/scenario-$batch.yaml" >> "$work/simulate.log" 2>&1 \
    || fail "simulate"
  mkdir -p "$work/sc/passes"
  cp "$work/sc-$batch/roads.geojson" "$work/sc/roads.geojson"  # the same road in every batch
  for f in "$work/sc-$batch"/passes/*.csv; do
    sed "s/^# vehicle_id=/# vehicle_id=b$batch-/" "$f" > "$work/sc/passes/b$batch-$(basename "$f")"
  done
  batch=$((batch + 1)); left=$((left - n))
done
samples=$(( $(cat "$work"/sc/passes/*.csv | grep -vc '^#\|^t_s') / $(ls "$work"/sc/passes | wc -l) ))
echo "campaign: $(ls "$work"/sc/passes | wc -l) passes of $samples samples on average"

"$store" --config "$src/config/services/profile-store.yaml" --db "$work/store.sqlite" \
  --roads "$work/sc/roads.geojson" > "$work/store.log" 2>&1 &
store_pid=$!; pids+=("$store_pid")
"$solver" --config "$src/config/services/fleet-solver.yaml" --roads "$work/sc/roads.geojson" \
  --state "$work/solver.sqlite" > "$work/solver.log" 2>&1 &
solver_pid=$!; pids+=("$solver_pid")

per_process=$(awk -v r="$rate" -v p="$processes" 'BEGIN { printf "%.6f", r / p }')
agent_pids=()
for k in $(seq 0 $((processes - 1))); do
  "$agents" --dds "$src/config/dds/dds.yaml" --passes "$work/sc/passes" --shard "$k" --shards "$processes" \
    --rate "$per_process" --duration-s "$duration" --drain-s 180 --spool "$work/agent-$k.sqlite" \
    > "$work/agent-$k.log" 2>&1 &
  agent_pids+=($!); pids+=($!)
done
t0=$(date +%s.%N)
echo "t_s,solver_rss_mib,store_rss_mib,agents_rss_mib,passes_accepted,queue_length,solver_heap_mib" > "$work/rss.csv"
sample() {
  local t now st acc q heap agents_rss=""
  now=$(date +%s.%N); t=$(awk -v a="$t0" -v b="$now" 'BEGIN { printf "%.0f", b - a }')
  # A status snapshot can miss the solver's health sample under load: read it again (up
  # to 3 times) and leave a missing sample as -1, which the checks below skip.
  for _ in 1 2 3; do
    st=$("$fleetctl" status --json --timeout 2 2>/dev/null || echo '[]')
    read -r acc q heap < <(python3 -c '
import json, sys
for s in json.loads(sys.argv[1]):
    if s.get("service_kind") == "fleet-solver":
        c = s["counters"]
        print(int(c.get("passes_accepted", -1)), int(c.get("queue_length", -1)), "%.1f" % c.get("heap_between_solves_mib", -1))
        break
else:
    print(-1, -1, -1)' "$st")
    [[ $acc != -1 ]] && break
  done
  for p in "${agent_pids[@]}"; do agents_rss+="$(rss "$p") "; done
  echo "$t,$(rss "$solver_pid"),$(rss "$store_pid"),${agents_rss% },$acc,$q,$heap" | tee -a "$work/rss.csv"
}
running=1
while [[ $running == 1 ]]; do
  sample
  running=0
  for p in "${agent_pids[@]}"; do kill -0 "$p" 2>/dev/null && running=1; done
  [[ $running == 1 ]] && sleep 8
done
fails=0
for i in "${!agent_pids[@]}"; do
  rc=0; wait "${agent_pids[$i]}" || rc=$?
  grep RESULT "$work/agent-$i.log" || true
  [[ $rc == 0 ]] || { echo "agent process $i exited with $rc"; fails=1; }
done
[[ $fails == 0 ]] || fail "an agent process lost, rejected or duplicated passes"
kill -0 "$solver_pid" && kill -0 "$store_pid" || fail "a service died"
released=$(grep -h RESULT "$work"/agent-*.log | sed -E 's/.*released ([0-9]+).*/\1/' | awk '{ s += $1 } END { print s }')
stored=$(sqlite3 "$work/solver.sqlite" "SELECT count(*) FROM passes WHERE accepted=1")
echo "zero loss: $released passes released, $stored accepted passes in the solver's state DB"
[[ $stored == "$released" ]] || fail "state DB holds $stored accepted passes, $released released"

python3 - "$work/rss.csv" "$rate" "$duration" "$samples" "$vehicles" <<'PY' || fail "rate or memory check"
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if int(r["passes_accepted"]) >= 0]  # -1: no sample
rate, duration, samples, vehicles = float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
steady = max(duration / 3, vehicles / rate + 10)
def at_or_before(t):  # last sample at or before t
    best = rows[0]
    for r in rows:
        if float(r["t_s"]) <= t: best = r
    return best
def at_or_after(t):  # first sample at or after t (a sample taken late must not reach back into warm-up)
    return next((r for r in rows if float(r["t_s"]) >= t), rows[-1])
a, b = at_or_after(steady), at_or_before(duration)
ta, tb = float(a["t_s"]), float(b["t_s"])
if tb <= ta:
    sys.exit(f"no steady window: first sample after t={steady:.0f} s is at {ta:.0f} s, last before the end at {tb:.0f} s")
acc = (int(b["passes_accepted"]) - int(a["passes_accepted"])) / (tb - ta)
ok = True
print(f"rate: offered {rate:.2f} passes/s, accepted {acc:.2f} passes/s from t={ta:.0f} to {tb:.0f} s; "
      f"solver queue {b['queue_length']} at t={tb:.0f} s")
ok &= acc >= 0.9 * rate and int(b["queue_length"]) <= rate * 10
arrived = (int(b["passes_accepted"]) - int(a["passes_accepted"])) * samples * 16 / 2**20
ds = float(b["solver_rss_mib"]) - float(a["solver_rss_mib"])
dh = float(b["solver_heap_mib"]) - float(a["solver_heap_mib"])
dp = float(b["store_rss_mib"]) - float(a["store_rss_mib"])
dag = [float(y) - float(x) for x, y in zip(a["agents_rss_mib"].split(), b["agents_rss_mib"].split())]
print(f"memory from t={ta:.0f} to {tb:.0f} s: fleet-solver heap between solves {float(a['solver_heap_mib']):.1f} -> "
      f"{float(b['solver_heap_mib']):.1f} MiB ({dh:+.1f}; VmRSS {float(a['solver_rss_mib']):.1f} -> "
      f"{float(b['solver_rss_mib']):.1f} MiB, {ds:+.1f}, not checked), profile-store "
      f"{float(a['store_rss_mib']):.1f} -> {float(b['store_rss_mib']):.1f} MiB ({dp:+.1f}), agents "
      + ", ".join(f"{d:+.1f}" for d in dag) + f" MiB; pass data arrived meanwhile {arrived:.1f} MiB; bound +16 MiB each")
print("agents from t=%.0f to %.0f s: " % (ta, tb) + ", ".join(f"{x} -> {y}" for x, y in zip(a["agents_rss_mib"].split(), b["agents_rss_mib"].split())) + " MiB")
ok &= float(a["solver_heap_mib"]) > 0 and dh <= 16 and dp <= 16 and all(d <= 16 for d in dag)
sys.exit(0 if ok else 1)
PY
kill -TERM "$solver_pid" "$store_pid"; wait "$solver_pid" "$store_pid" || fail "a service did not exit cleanly"
pids=()
keep=0
echo "PASS"
